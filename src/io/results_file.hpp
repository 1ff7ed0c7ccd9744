#pragma once
#include <string>
#include <vector>

#include "io/hdf5_handle.hpp"
#include "model/features.hpp"
#include "scene/scene.hpp"
#include "sim/replica_result.hpp"

namespace hopper {

/// The HDF5 results file of a run: a table /results with one row per replica (a compound
/// dataset, read in h5py as a structured array), the scene text and the derived feature set
/// as attributes of the root, and optional snapshots under /snapshots (SnapshotWriter).
/// Each row is flushed to disk as soon as it is appended.
class ResultsFile {
public:
    /// Creates the file (or, with `reopen`, opens an existing one of the same scene).
    ResultsFile(const std::string& path, const SceneDesc& scene, const Features& features,
                bool reopen = false);
    void append(const ReplicaResult& row);
    hid_t handle() const { return m_file.get(); }
    const std::string& path() const { return m_path; }

    /// Reads the rows back (tests, tools).
    static std::vector<ReplicaResult> read_rows(const std::string& path);

private:
    std::string m_path;
    H5Handle m_file;
};

/// The /results table (the row layout of ResultsFile) in any open HDF5 file: created empty,
/// rows appended (and flushed), rows read back. The study file uses the same layout.
void create_results_table(hid_t file);
void append_results(hid_t file, const std::vector<ReplicaResult>& rows);
std::vector<ReplicaResult> read_results(hid_t file);

/// The scene's geometry and parameters as attributes of `obj` (SI units), for the tools:
/// particle_diameter, particle_density, particle_count, funnel_diameter, orifice_diameter,
/// cone_angle (deg), rough_floor (0/1), time_step, young_modulus (after young_modulus_scale),
/// young_modulus_scale, restitution, friction, gravity, exit_depth, clog_window, time_limit,
/// poisson_ratio, wall_young_modulus (inf: rigid), wall_poisson_ratio, wall_restitution,
/// wall_friction, neighbor_skin, friction_cap_spring (1: the cap on the spring alone),
/// clog_speed, clog_region (orifice diameters), removal_depth.
void write_scene_attributes(hid_t obj, const SceneDesc& scene);

}  // namespace hopper
