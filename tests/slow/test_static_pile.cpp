// A dense static pile held for a million steps (docs/validation.md, "Hard cases"): its kinetic
// energy never rises above the settled pile's, and no particle creeps into a wall.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/replica_run.hpp"
#include "test_support.hpp"

using namespace hopper;

TEST(StaticPile, HeldForAMillionStepsItNeverGainsEnergyOrSinksIntoAWall) {
    std::string text = load_scene(HOPPER_SOURCE_DIR "/input/test_tiny_hopper.yaml").text;
    const SceneDesc s = parse_scene(text + "stages: [pour, settle]\n", "tiny hopper, pour and settle");
    ReplicaRun settle(s, make_cpu_backend(derive_features(s), make_sim_params(s)));
    settle.run();
    SimState pile;
    settle.backend().store(pile);
    ASSERT_EQ(pile.particles.size(), 250u);

    auto hold = make_cpu_backend(derive_features(s), make_sim_params(s));
    hold->load(pile);
    hold->set_baffle(true);
    StepCounters c;
    // the settle criterion leaves ~1 mm/s of creep; let the last rearrangements die out first
    hold->advance(200000, c);
    const int64_t start = hold->observe().kinetic_energy;
    int when = -1;
    int64_t highest = start, last = start;
    const Real r = s.radius(), wall = s.funnel_diameter / 2;
    Real lowest_gap = 1e300;  // smallest centre distance to the floor or cylinder, over radii
    for (int k = 0; k < 1000; ++k) {
        hold->advance(1000, c);
        const Observation o = hold->observe();
        ASSERT_EQ(o.nonfinite, 0);
        ASSERT_EQ(o.escaped, 0);
        if (o.kinetic_energy > highest) when = k;
        highest = std::max(highest, o.kinetic_energy);
        last = o.kinetic_energy;
        if (k % 100 == 99) {
            SimState st;
            hold->store(st);
            for (std::size_t i = 0; i < st.particles.size(); ++i) {
                const Vec3 x = st.particles.position[i];
                lowest_gap = std::min({lowest_gap, x.z / r, (wall - std::hypot(x.x, x.y)) / r});
            }
        }
    }
    std::printf("1e6 steps held: kinetic energy %lld -> %lld (highest %lld at check %d, energy "
                "units); closest approach to a wall %.4f radii\n",
                static_cast<long long>(start), static_cast<long long>(last),
                static_cast<long long>(highest), when, lowest_gap);
    EXPECT_LE(highest, start) << "the held pile gained kinetic energy";
    EXPECT_LE(last, start);
    EXPECT_GT(lowest_gap, 0.99) << "a particle sank more than 1 % of a radius into a wall";
}
