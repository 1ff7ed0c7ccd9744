#include "decomposition/ownership_map.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "core/error.hpp"

#ifdef HOPPER_WITH_METIS
#include <metis.h>
#endif

namespace hopper {

namespace {
int clamp_index(Real t, int n) {
    if (!(t >= 0)) return 0;  // also NaN
    return t >= n ? n - 1 : static_cast<int>(t);
}
}  // namespace

int CoarseGrid::layer_of(Real z) const { return clamp_index(std::floor((z - origin.z) / cell), nz); }

int CoarseGrid::cell_of(Vec3 x) const {
    const int ix = clamp_index(std::floor((x.x - origin.x) / cell), nx);
    const int iy = clamp_index(std::floor((x.y - origin.y) / cell), ny);
    return (layer_of(x.z) * ny + iy) * nx + ix;
}

CoarseGrid make_coarse_grid(Real half_width, Real z_bottom, Real z_top, Real ghost_width) {
    if (!(ghost_width > 0) || !(z_top > z_bottom) || !(half_width > 0))
        throw RunError("the coarse grid needs a positive ghost width, width and height");
    CoarseGrid g;
    g.cell = ghost_width;
    g.origin = {-half_width, -half_width, z_bottom};
    g.nx = g.ny = std::max(1, static_cast<int>(std::floor(2 * half_width / ghost_width)));
    g.nz = std::max(1, static_cast<int>(std::floor((z_top - z_bottom) / ghost_width)));
    // cells at least the ghost width: stretch them to cover the box exactly
    g.cell = std::max(2 * half_width / g.nx, (z_top - z_bottom) / g.nz);
    return g;
}

std::vector<double> OwnershipMap::rank_costs(const std::vector<double>& cell_cost) const {
    std::vector<double> c(ranks, 0);
    for (std::size_t k = 0; k < owner.size(); ++k) c[owner[k]] += cell_cost[k];
    return c;
}

double OwnershipMap::imbalance(const std::vector<double>& cell_cost) const {
    const std::vector<double> c = rank_costs(cell_cost);
    const double total = std::accumulate(c.begin(), c.end(), 0.0);
    if (total <= 0) return 1;
    return *std::max_element(c.begin(), c.end()) / (total / ranks);
}

OwnershipMap make_slab_map(const CoarseGrid& grid, const std::vector<double>& cell_cost, int ranks) {
    if (ranks < 1) throw RunError("a decomposition needs at least one rank");
    if (ranks > grid.nz)
        throw RunError(fmt::format(
            "{} ranks cannot share the funnel in slabs: it is {} ghost widths ({:.3g} mm each) "
            "tall, and a slab thinner than the ghost width cannot work; use at most {} ranks "
            "or decomposition: graph",
            ranks, grid.nz, grid.cell * 1e3, grid.nz));
    // cost per z layer; an empty pile is split by layers
    std::vector<double> layer(grid.nz, 0);
    const int per_layer = grid.nx * grid.ny;
    for (int k = 0; k < grid.cells(); ++k) layer[k / per_layer] += cell_cost[k];
    double total = std::accumulate(layer.begin(), layer.end(), 0.0);
    if (total <= 0) {
        std::fill(layer.begin(), layer.end(), 1.0);
        total = grid.nz;
    }
    // boundary r: the first layer where the cumulative cost reaches r/ranks of the total,
    // keeping at least one layer per slab on each side
    std::vector<int> start(ranks + 1, 0);
    start[ranks] = grid.nz;
    double cumulative = 0;
    int z = 0;
    for (int r = 1; r < ranks; ++r) {
        const double target = total * r / ranks;
        while (z < grid.nz && cumulative + layer[z] / 2 < target) cumulative += layer[z++];
        start[r] = std::clamp(z, start[r - 1] + 1, grid.nz - (ranks - r));
        while (z < start[r]) cumulative += layer[z++];
    }
    OwnershipMap m;
    m.grid = grid;
    m.ranks = ranks;
    m.method = "slabs";
    m.owner.resize(grid.cells());
    for (int r = 0; r < ranks; ++r)
        for (int zz = start[r]; zz < start[r + 1]; ++zz)
            std::fill_n(m.owner.begin() + zz * per_layer, per_layer, r);
    return m;
}

OwnershipMap make_graph_map(const CoarseGrid& grid, const std::vector<double>& cell_cost, int ranks) {
    if (ranks < 1) throw RunError("a decomposition needs at least one rank");
    if (ranks > grid.cells())
        throw RunError(fmt::format("{} ranks but only {} coarse cells: use at most {} ranks",
                                   ranks, grid.cells(), grid.cells()));
    OwnershipMap m;
    m.grid = grid;
    m.ranks = ranks;
    m.method = "graph";
    m.owner.assign(grid.cells(), 0);
    if (ranks == 1) return m;
#ifdef HOPPER_WITH_METIS
    // the face-neighbour graph of the coarse cells, CSR
    std::vector<idx_t> xadj{0}, adjncy, vwgt;
    const double max_cost = std::max(1.0, *std::max_element(cell_cost.begin(), cell_cost.end()));
    // the weights' sum must fit METIS's 32-bit idx_t (a million-particle box overflowed it at a
    // scale of 1e4, and METIS then put every cell on one rank): at most 2^30 in all
    const double relative = std::accumulate(cell_cost.begin(), cell_cost.end(), 0.0) / max_cost;
    const double scale = std::min(1e4, (double(1 << 30) - grid.cells()) / std::max(relative, 1.0));
    for (int z = 0; z < grid.nz; ++z)
        for (int y = 0; y < grid.ny; ++y)
            for (int x = 0; x < grid.nx; ++x) {
                const int k = (z * grid.ny + y) * grid.nx + x;
                // integer weights, at least 1 so empty cells still count a little
                vwgt.push_back(1 + static_cast<idx_t>(std::llround(scale * cell_cost[k] / max_cost)));
                const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z},
                                      {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
                for (const auto& n : nb) {
                    if (n[0] < 0 || n[0] >= grid.nx || n[1] < 0 || n[1] >= grid.ny || n[2] < 0 ||
                        n[2] >= grid.nz)
                        continue;
                    adjncy.push_back((n[2] * grid.ny + n[1]) * grid.nx + n[0]);
                }
                xadj.push_back(static_cast<idx_t>(adjncy.size()));
            }
    idx_t nvtxs = grid.cells(), ncon = 1, nparts = ranks, objval = 0;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED] = 1;  // the same map on every rank and every run
    std::vector<idx_t> part(nvtxs, 0);
    const int rc = METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(),
                                       nullptr, nullptr, &nparts, nullptr, nullptr, options,
                                       &objval, part.data());
    if (rc != METIS_OK) throw RunError(fmt::format("METIS_PartGraphKway failed (code {})", rc));
    for (int k = 0; k < grid.cells(); ++k) m.owner[k] = static_cast<int32_t>(part[k]);
    return m;
#else
    throw RunError("decomposition: graph needs a build with METIS (install libmetis-dev and "
                   "configure with -DHOPPER_ENABLE_METIS=ON)");
#endif
}

std::vector<double> cell_costs(const CoarseGrid& grid, const std::vector<Vec3>& positions,
                               const std::vector<int64_t>& row_start) {
    std::vector<double> cost(grid.cells(), 0);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const double contacts = i + 1 < row_start.size() ? row_start[i + 1] - row_start[i] : 0;
        cost[grid.cell_of(positions[i])] += 1 + contacts;
    }
    return cost;
}

}  // namespace hopper
