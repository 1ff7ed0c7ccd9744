#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace hopper {

/// How the particles enter the funnel.
enum class PourMode {
    Layers,   ///< the study's procedure: random non-overlapping layers on the insertion plane
    Lattice,  ///< a jittered loose lattice filling the funnel (fast pile for tests and benches)
    Given,    ///< an explicit list of particles (verification scenes)
};

/// The arithmetic of the contact forces and the integration (docs/architecture.md "Precision modes").
enum class Precision {
    Double,  ///< double throughout: the reference
    Mixed,   ///< positions, velocities, overlaps and the integration in double; contact forces in float
    Float,   ///< float throughout
};
const char* precision_name(Precision p);
/// The mode named "double", "mixed" or "float"; nothing for any other name.
std::optional<Precision> precision_from_name(const std::string& name);

/// One explicitly given particle (PourMode::Given).
struct GivenParticle {
    Vec3 position, velocity, angular_velocity;
    Real diameter = 0;  ///< its own size; 0: particles.diameter
    Real density = 0;   ///< its own density; 0: particles.density
    int line = 0;  ///< scene-file line, for error messages
    int64_t source_id = -1;  ///< its id in pour.file (pour.mode file), for error messages
};

/// Elastic and contact properties of one material.
struct MaterialDesc {
    Real young_modulus = 70e9;  ///< E [Pa]
    Real poisson_ratio = 0.25;  ///< nu [-]
    Real friction = 0.2;        ///< mu with the particles [-]
    Real restitution = 0.8;     ///< e with the particles [-]
};

/// A validated scene, all lengths in metres and times in seconds. Produced by load_scene();
/// the format is documented in input/SCHEMA.md.
struct SceneDesc {
    std::string path;  ///< file it came from
    std::string text;  ///< the file's text, stored with the results

    // particles
    int64_t count = 0;
    Real diameter = 1e-3;
    Real density = 2500;
    MaterialDesc particle;
    MaterialDesc wall;  ///< defaults to the particle material
    bool clamp_tensile = false;
    /// Coulomb cap on the spring part only (docs/model.md §4, spring cap); false: on the total force
    bool cap_spring_only = false;

    // funnel
    Real funnel_diameter = 15e-3;   ///< D0
    Real orifice_diameter = 3e-3;   ///< D
    Real cone_angle_deg = 0;        ///< theta from the horizontal; 0 = flat bottom
    Real cylinder_wall_speed = 0;   ///< upward sliding speed of the cylinder's surface [m/s]
    /// A floor of glued spheres on the flat bottom (scene/rough_floor.hpp) instead of the
    /// smooth plane: what holds a heap when rolling is free (docs/validation.md V-16)
    bool rough_floor = false;

    Real gravity = 9.81;  ///< along -z [m/s^2]
    Real time_step = 5e-7;           ///< used [s]: as given (or t_R fraction), x scale^(-2/5)
    Real time_step_given = 5e-7;     ///< as written, for the unsoftened material [s]
    Real time_step_rayleigh = 0;     ///< the fraction of t_R when given as "<x> t_R" (0: in s)
    Real young_modulus_scale = 1;    ///< stiffness softening applied to E (particles, walls)
    Real neighbor_skin = 1e-4;
    Precision precision = Precision::Double;

    // stages: pour is always run; settle and discharge may be left out
    bool run_settle = true;
    bool run_discharge = true;

    // pour
    PourMode pour_mode = PourMode::Layers;
    Real pour_height = 40e-3;        ///< insertion plane (Layers) / fill top (Lattice) [m]
    Real pour_speed = 0.5;           ///< mean downward initial speed [m/s]
    Real pour_speed_spread = 0.05;   ///< amplitude of the random velocity components [m/s]
    uint64_t seed = 1;
    std::vector<GivenParticle> given;   ///< pour.mode given, or read from pour.file
    std::string pour_file;             ///< pour.mode file: the file the particles came from
    Real overlap_tolerance = 1e-6;     ///< given particles may overlap by this much [m]
    std::string initial_overlaps;      ///< how they overlap (scene/initial_overlaps.hpp)

    // settle
    Real settle_kinetic_energy = 0;  ///< threshold per particle [J]; 0 = derived default
    Real settle_max_time = 2.0;      ///< settle time limit [s]
    Real settle_open_at = 0;         ///< open at this time since the pour began [s]; 0: the rules above

    // discharge
    Real exit_depth = 1e-3;      ///< a particle is out when its centre is this far below z = 0
    Real removal_depth = 5e-3;   ///< removed this far below z = 0
    Real clog_window = 0.3;      ///< no exit for this long ... [s]
    Real clog_speed = 5e-3;      ///< ... and every particle near the orifice slower than this
    Real clog_region = 3;        ///< "near": within this many orifice diameters of its centre
    Real rest_window = 0.05;     ///< the clog is certain after no exit for this long ...
    Real rest_speed = 5e-4;      ///< ... with every particle near the orifice slower than this
    bool stop_at_rest = true;    ///< end there (false: record that moment, wait the full window)
    Real discharge_time_limit = 5.0;  ///< censored after this long without a clog [s]

    // domain decomposition (runs over several MPI ranks)
    bool decomposition_graph = false;  ///< the METIS map instead of slabs along the axis
    int64_t rebalance_every = 20;      ///< rebuilds between rebalances by measured cost (0: never)

    // output and bookkeeping
    int64_t check_every = 200;     ///< steps between stage checks
    int64_t snapshot_every = 0;    ///< steps between snapshots; 0 = none

    Real radius() const { return diameter / 2; }
    /// Radius and mass of given particle k (its own diameter and density, or the scene's).
    Real given_radius(std::size_t k) const;
    Real given_mass(std::size_t k) const;
    /// The largest particle radius of the scene (neighbour cells, ghost layers).
    Real max_radius() const;
    Real particle_mass() const;
    bool has_cone() const { return cone_angle_deg > 0; }
};

/// Reads, checks and converts a scene file. Throws SceneError (file:line, what is wrong and
/// what to do) on unknown keys, wrong types and impossible values.
SceneDesc load_scene(const std::string& path);
/// Same, from text (path used in messages only).
SceneDesc parse_scene(const std::string& text, const std::string& path);

}  // namespace hopper
