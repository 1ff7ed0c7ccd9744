// The closed-system energy watchdog, fed as the GPU replica pool feeds it: at the check that ends
// the pour the pool sees the stage already in Settle but totals from before the last layer
// entered; the layer's potential energy must not count as energy from nowhere. Growth after that
// must.
#include <gtest/gtest.h>

#include "sim/closed_energy_watchdog.hpp"
#include "sim/observation.hpp"
#include "test_support.hpp"

using namespace hopper;

TEST(ClosedEnergyWatchdog, TheLastLayerIsNoEnergyFromNowhereButLaterGrowthIs) {
    const SceneDesc s = test::lattice_pile();
    const Real unit = 1e-12;  // J per energy unit
    ClosedEnergyWatchdog w(s, unit);
    const int64_t n = 200;
    // the slack per look is the previous kinetic energy plus 0.1 m g d per particle
    const Real slack = 0.1 * n * s.particle_mass() * s.gravity * s.diameter;
    const auto pe_units = [&](Real joules) { return static_cast<int64_t>(joules / (unit * kPotentialUnits)); };
    StageState st;
    st.stage = Stage::Pour;
    st.counters.step = 1000;
    EXPECT_TRUE(w.look(st, 0, pe_units(1.0), n).empty());
    st.stage = Stage::Settle;  // the check that ended the pour: stage updated, totals from before
    st.counters.step = 2000;
    st.pour_end_step = 2000;
    EXPECT_TRUE(w.look(st, 0, pe_units(1.0), n).empty());
    st.counters.step = 3000;  // the last layer is in: far more potential energy than the slack
    EXPECT_TRUE(w.look(st, 0, pe_units(1.0 + 100 * slack), n + 50).empty());
    st.counters.step = 4000;  // settling: the energy falls
    EXPECT_TRUE(w.look(st, 0, pe_units(1.0 + 99 * slack), n + 50).empty());
    st.counters.step = 5000;  // and now rises by more than the slack: from nowhere
    const std::string grew = w.look(st, 0, pe_units(1.0 + 101.5 * slack), n + 50);
    EXPECT_NE(grew.find("the energy of the closed pile grew"), std::string::npos) << grew;
    EXPECT_NE(grew.find("within 1000 steps"), std::string::npos) << grew;
}
