#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace hopper {

/// An initial state read from a file (`pour.mode: file`, input/SCHEMA.md): one entry per
/// sphere, sorted by the file's ids.
struct PackParticle {
    int64_t id = 0;
    Vec3 position, velocity, angular_velocity;
    Real diameter = 0;  ///< 0: the file gives none (the scene's)
};

/// How to read it. Lengths (positions, diameters) and speeds are multiplied by `length_unit`
/// (1 for metres and m/s, 1e-3 for mm and mm/s, d for particle diameters), spins are rad/s,
/// then `offset` [m] is added to the positions.
struct PackFileSpec {
    std::string path;
    std::string format;  ///< csv, lammps, lammps-data or hopper; empty: from the extension
    Real length_unit = 1;
    Vec3 offset{};
    int64_t step = -1;   ///< a LAMMPS dump's TIMESTEP or a hopper snapshot's step; -1: the last
};

/// The format a path's extension names (csv; dump, lammpstrj, liggghts: lammps; data:
/// lammps-data; h5, hdf5: hopper), or "" when it names none.
std::string pack_format_of(const std::string& path);

/// Reads the file. RunError names the file, the line (or dataset) and what is wrong: a missing
/// column, a number that does not parse, an id twice, a step the file lacks.
/// - csv: a header line naming the columns id, x, y, z and optionally vx vy vz, wx wy wz,
///   diameter or radius (any order, comma separated, '#' lines skipped);
/// - lammps: a text dump (LAMMPS, LIGGGHTS) with ITEM: ATOMS and the columns id, x y z (or
///   xu yu zu), optionally vx vy vz, omegax omegay omegaz, radius or diameter;
/// - lammps-data: a LAMMPS/LIGGGHTS data file of atom_style granular (read_data): its Atoms
///   section, `id type diameter density x y z`, and its Velocities section, `id vx vy vz wx wy
///   wz` (tools/to_liggghts writes one);
/// - hopper: a results file's /snapshots/<step> (the glued spheres of a rough floor left out).
std::vector<PackParticle> read_pack_file(const PackFileSpec& spec);

}  // namespace hopper
