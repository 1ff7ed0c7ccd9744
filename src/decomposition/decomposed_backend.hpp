#pragma once
#include <memory>

#include "decomposition/ownership_map.hpp"
#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "sim/backend.hpp"
#include "sim/comm.hpp"

namespace hopper {

/// Slabs of equal height along the funnel axis over the scene's cell-grid extent, coarse
/// cells of the ghost width 2 r_max + skin.
OwnershipMap default_slab_map(const SimParams& params, int ranks);

/// Where one rank's time went, and what it holds (for the decomposition benchmark).
struct DecompositionStats {
    int64_t steps = 0, rebuilds = 0, rebalances = 0;
    double step_seconds = 0;       ///< whole steps
    double halo_seconds = 0;       ///< ghost refreshes between rebuilds
    double migration_seconds = 0;  ///< rebuilds: migration, ghost planning and rows
    int64_t owned = 0, ghosts = 0, contacts = 0;  ///< now
    // what this rank sends (the decomposition's projection, bench/results/decomposition.md)
    int64_t ghosts_sent = 0;         ///< ghost refreshes sent each step, now
    int64_t refresh_bytes = 0;       ///< their bytes per step, now
    int64_t migrants = 0;            ///< particles sent to another rank at rebuilds, so far
    int64_t rebuild_bytes = 0;       ///< bytes sent to other ranks at rebuilds, so far
};

/// A backend of one rank of a decomposition.
class DecomposedBackend : public Backend {
public:
    virtual DecompositionStats stats() const = 0;
};

/// The CPU backend of one rank of a domain decomposition (src/cpu/decomposed_cpu_backend.cpp):
/// owned particles and ghosts in one id-ordered store, migration with wall histories and
/// contact rows at each rebuild, ghosts refreshed every step. Same results, bit for bit, as
/// the one-rank backend. Every `rebalance_every` rebuilds (0: never) the boundaries move to
/// balance the measured cost, as the pile drains.
std::unique_ptr<DecomposedBackend> make_decomposed_cpu_backend(const Features& features,
                                                               const SimParams& params,
                                                               const Comm& comm,
                                                               const OwnershipMap& map,
                                                               int rebalance_every = 20);

}  // namespace hopper
