#pragma once
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "state/particle_record.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// One rank's particles of a decomposition, as planned on the host at each rebuild.
struct LocalState {
    ParticleStore p;               ///< owned particles and ghosts, in id order
    std::vector<uint8_t> owned;    ///< 1 for owned, 0 for ghosts
    ContactRows rows;              ///< every local particle's row (a ghost's is not used)
    std::vector<Vec3> reference;   ///< positions at the rebuild
    std::vector<std::vector<int32_t>> send;         ///< owned local indices sent to each rank
    std::vector<std::vector<int32_t>> ghost_slots;  ///< local indices of each rank's ghosts
};

}  // namespace hopper
