// The cell-ownership maps of the domain decomposition: slabs placed by cost, the METIS graph
// partition, and the refusal of decompositions that cannot work.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "core/error.hpp"
#include "decomposition/ownership_map.hpp"

using namespace hopper;

namespace {

// a 15 mm wide, 45 mm tall funnel; ghost width 2.2 mm
CoarseGrid funnel_grid() { return make_coarse_grid(7.5e-3, 0, 45e-3, 2.2e-3); }

TEST(OwnershipMap, CoarseCellsAreAtLeastTheGhostWidth) {
    const CoarseGrid g = funnel_grid();
    EXPECT_GE(g.cell, 2.2e-3);
    EXPECT_EQ(g.nz, 20);  // floor(45 / 2.2)
    EXPECT_EQ(g.cell_of({-1, -1, -1}), 0);  // clamped in
    EXPECT_EQ(g.cell_of({1, 1, 1}), g.cells() - 1);
}

TEST(OwnershipMap, SlabsOfAnEvenLoadHaveEqualThickness) {
    const CoarseGrid g = funnel_grid();
    const std::vector<double> cost(g.cells(), 1.0);
    const OwnershipMap m = make_slab_map(g, cost, 4);
    const std::vector<double> c = m.rank_costs(cost);
    for (double x : c) EXPECT_DOUBLE_EQ(x, g.cells() / 4.0);
    // slabs are contiguous along the axis, rank 0 at the bottom
    for (int k = 1; k < g.cells(); ++k) EXPECT_LE(m.owner[k - 1], m.owner[k]);
}

TEST(OwnershipMap, SlabsFollowThePile) {
    // the pile's cost falls off with height: slabs near the bottom are thinner
    const CoarseGrid g = funnel_grid();
    std::vector<double> cost(g.cells());
    for (int k = 0; k < g.cells(); ++k) cost[k] = 100.0 / (1 + k / (g.nx * g.ny));
    const OwnershipMap m = make_slab_map(g, cost, 3);
    EXPECT_LT(m.imbalance(cost), 1.35);
    const int per_layer = g.nx * g.ny;
    int thickness0 = 0, thickness2 = 0;
    for (int z = 0; z < g.nz; ++z) {
        thickness0 += m.owner[z * per_layer] == 0;
        thickness2 += m.owner[z * per_layer] == 2;
    }
    EXPECT_LT(thickness0, thickness2);
    EXPECT_LT(make_slab_map(g, cost, 3).imbalance(cost),
              make_slab_map(g, std::vector<double>(g.cells(), 0), 3).imbalance(cost));
}

TEST(OwnershipMap, RefusesSlabsThinnerThanTheGhostWidth) {
    const CoarseGrid g = funnel_grid();
    const std::vector<double> cost(g.cells(), 1.0);
    EXPECT_NO_THROW(make_slab_map(g, cost, g.nz));
    try {
        make_slab_map(g, cost, g.nz + 1);
        FAIL() << "accepted more slabs than ghost-width layers";
    } catch (const RunError& e) {
        EXPECT_NE(std::string(e.what()).find("at most 20 ranks"), std::string::npos) << e.what();
    }
    EXPECT_THROW(make_graph_map(g, cost, g.cells() + 1), RunError);
}

#ifdef HOPPER_WITH_METIS
TEST(OwnershipMap, GraphPartitionIsBalancedAndRepeatable) {
    const CoarseGrid g = funnel_grid();
    std::vector<double> cost(g.cells());
    for (int k = 0; k < g.cells(); ++k) cost[k] = 1 + (k % 7);
    const OwnershipMap m = make_graph_map(g, cost, 4);
    std::set<int> ranks(m.owner.begin(), m.owner.end());
    EXPECT_EQ(ranks, (std::set<int>{0, 1, 2, 3}));
    EXPECT_LT(m.imbalance(cost), 1.1);
    EXPECT_EQ(make_graph_map(g, cost, 4).owner, m.owner);  // every rank computes the same map
}

// A wide box of many small coarse cells, most holding one or two particles: scaled to 1e4
// per unit of the fullest cell, its weights once summed past METIS's 32-bit range, and every
// cell went to one rank (seen on input/box_1M.yaml).
TEST(OwnershipMap, GraphPartitionOfAWideBoxOfManyCellsIsBalanced) {
    const CoarseGrid g = make_coarse_grid(55e-3, 0, 44e-3, 1.1e-3);
    std::vector<double> cost(g.cells(), 0.0);
    const int full_layers = 3 * g.nz / 4;
    for (int k = 0; k < g.cells(); ++k)
        if (k / (g.nx * g.ny) < full_layers) cost[k] = 1;  // one particle each
    const double relative = std::accumulate(cost.begin(), cost.end(), 0.0);  // over the fullest, 1
    ASSERT_GT(1e4 * relative, 2.2e9) << "the weights must pass 2^31 at the old scale";
    const OwnershipMap m = make_graph_map(g, cost, 4);
    EXPECT_LT(m.imbalance(cost), 1.1);
}
#else
TEST(OwnershipMap, GraphPartitionNeedsMetis) {
    const CoarseGrid g = funnel_grid();
    EXPECT_THROW(make_graph_map(g, std::vector<double>(g.cells(), 1.0), 2), RunError);
}
#endif

TEST(OwnershipMap, CellCostCountsParticlesAndTheirContacts) {
    const CoarseGrid g = funnel_grid();
    const std::vector<Vec3> x{{0, 0, 1e-3}, {0, 0, 1.1e-3}, {0, 0, 40e-3}};
    const std::vector<int64_t> rows{0, 3, 5, 5};
    const std::vector<double> c = cell_costs(g, x, rows);
    EXPECT_DOUBLE_EQ(c[g.cell_of(x[0])], 1 + 3 + 1 + 2);
    EXPECT_DOUBLE_EQ(c[g.cell_of(x[2])], 1);
}

}  // namespace
