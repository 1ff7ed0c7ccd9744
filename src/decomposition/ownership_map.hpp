#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace hopper {

/// Coarse cells over the funnel, the unit of ownership in a domain decomposition (src/decomposition/README.md). A cell is at least the ghost width (2 r_max + skin) wide, so a
/// rank's ghosts always come from the cells next to its own. Centres outside are clamped in.
struct CoarseGrid {
    Vec3 origin{};
    Real cell = 0;
    int nx = 1, ny = 1, nz = 1;

    int cells() const { return nx * ny * nz; }
    int layer_of(Real z) const;  ///< z index, clamped
    int cell_of(Vec3 x) const;   ///< (z * ny + y) * nx + x, clamped
};

/// Coarse cells of ghost width or more covering [-half, half]^2 x [z_bottom, z_top].
CoarseGrid make_coarse_grid(Real half_width, Real z_bottom, Real z_top, Real ghost_width);

/// Which rank owns each coarse cell. The halo and migration code works from this map alone
/// and does not care which method produced it.
struct OwnershipMap {
    CoarseGrid grid;
    int ranks = 1;
    std::vector<int32_t> owner;  ///< per coarse cell
    std::string method;          ///< "slabs" or "graph"

    int owner_of(Vec3 x) const { return owner[grid.cell_of(x)]; }
    /// Summed cost of each rank's cells.
    std::vector<double> rank_costs(const std::vector<double>& cell_cost) const;
    /// Largest rank cost over the mean (1 = perfect balance).
    double imbalance(const std::vector<double>& cell_cost) const;
};

/// Slabs along the funnel axis: contiguous z layers, boundaries placed so every rank carries
/// about the same summed cost (with no cost anywhere, the same number of layers). Refuses more
/// ranks than layers (a slab would be thinner than the ghost width).
OwnershipMap make_slab_map(const CoarseGrid& grid, const std::vector<double>& cell_cost, int ranks);

/// A METIS k-way partition of the coarse-cell graph (face neighbours, vertex weights = cost).
/// Refuses more ranks than cells; needs a build with METIS (RunError otherwise).
OwnershipMap make_graph_map(const CoarseGrid& grid, const std::vector<double>& cell_cost, int ranks);

/// Cost of each coarse cell: one unit per particle plus one per listed contact of its
/// particles (the force loop's work).
std::vector<double> cell_costs(const CoarseGrid& grid, const std::vector<Vec3>& positions,
                               const std::vector<int64_t>& row_start);

}  // namespace hopper
