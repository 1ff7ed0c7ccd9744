#pragma once
#include <memory>

#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "mpi/ownership_map.hpp"
#include "sim/backend.hpp"
#include "sim/comm.hpp"

namespace hopper {

/// Slabs of equal height along the funnel axis over the scene's cell-grid extent, coarse
/// cells of the ghost width 2 r_max + skin.
OwnershipMap default_slab_map(const SimParams& params, int ranks);

/// The CPU backend of one rank of a domain decomposition (src/cpu/decomposed_cpu_backend.cpp):
/// owned particles and ghosts in one id-ordered store, migration with wall histories and
/// contact rows at each rebuild, ghosts refreshed every step. Same results, bit for bit, as
/// the one-rank backend.
std::unique_ptr<Backend> make_decomposed_cpu_backend(const Features& features,
                                                     const SimParams& params, const Comm& comm,
                                                     const OwnershipMap& map);

}  // namespace hopper
