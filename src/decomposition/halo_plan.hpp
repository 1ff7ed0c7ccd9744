#pragma once
#include <cstdint>
#include <vector>

#include "decomposition/ownership_map.hpp"

namespace hopper {

/// Who needs copies of a rank's particles (src/decomposition/README.md). Coarse cells are
/// at least the ghost width (2 r_max + skin) wide, so a particle can be within the ghost width
/// of another rank's region only if that rank owns one of the 26 cells around the particle's
/// cell: those ranks get it as a ghost. The plan is made at each neighbour rebuild and used
/// to refresh the ghosts every step.
struct HaloPlan {
    /// send[r]: local indices (ascending) of the owned particles rank r receives as ghosts.
    std::vector<std::vector<int32_t>> send;

    std::size_t ghosts_sent() const;
};

/// The halo plan of `rank` for its active owned particles at `positions`.
HaloPlan plan_halo(const OwnershipMap& map, int rank, const std::vector<Vec3>& positions,
                   const std::vector<uint8_t>& active);

/// Destination rank of each owned particle after it moved: its cell's owner, -1 for particles
/// no longer active (removed below the outlet), which are dropped wherever they are.
std::vector<int32_t> migration_destinations(const OwnershipMap& map,
                                            const std::vector<Vec3>& positions,
                                            const std::vector<uint8_t>& active);

}  // namespace hopper
