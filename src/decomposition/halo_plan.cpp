#include "decomposition/halo_plan.hpp"

#include <algorithm>

namespace hopper {

std::size_t HaloPlan::ghosts_sent() const {
    std::size_t n = 0;
    for (const auto& s : send) n += s.size();
    return n;
}

HaloPlan plan_halo(const OwnershipMap& map, int rank, const std::vector<Vec3>& positions,
                   const std::vector<uint8_t>& active) {
    const CoarseGrid& g = map.grid;
    HaloPlan plan;
    plan.send.resize(map.ranks);
    std::vector<int> seen(map.ranks, -1);  // last particle added per destination
    for (std::size_t i = 0; i < positions.size(); ++i) {
        if (!active[i]) continue;
        const int c = g.cell_of(positions[i]);
        const int cx = c % g.nx, cy = (c / g.nx) % g.ny, cz = c / (g.nx * g.ny);
        for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, g.nz - 1); ++z)
            for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, g.ny - 1); ++y)
                for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, g.nx - 1); ++x) {
                    const int r = map.owner[(z * g.ny + y) * g.nx + x];
                    if (r == rank || seen[r] == static_cast<int>(i)) continue;
                    seen[r] = static_cast<int>(i);
                    plan.send[r].push_back(static_cast<int32_t>(i));
                }
    }
    return plan;
}

std::vector<int32_t> migration_destinations(const OwnershipMap& map,
                                            const std::vector<Vec3>& positions,
                                            const std::vector<uint8_t>& active) {
    std::vector<int32_t> dest(positions.size(), -1);
    for (std::size_t i = 0; i < positions.size(); ++i)
        if (active[i]) dest[i] = map.owner_of(positions[i]);
    return dest;
}

}  // namespace hopper
