// The hard cases that run on every backend (docs/validation.md, "Hard cases"): impacts far faster than the pour's
// at the study's dt = 5e-7 s, and a pile too soft for its weight, which the overlap watchdog
// must stop (on the GPU from the device's own overlap reduction). Each case runs in every
// precision mode.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "backend_fixture.hpp"
#include "core/error.hpp"
#include "sim/replica_run.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

class HardCasesOnBackends : public test::PerBackend {};

/// Study spheres (d = 1 mm, E = 70 GPa, e = 0.8, mu = 0.2) at relative speed v: a head-on pair
/// or one sphere onto the baffle plane, started `phase` x v dt before touching.
SceneDesc fast_impact(bool pair, Real v, Real phase, Precision precision) {
    const Real gap = 1e-7 + phase * v * 5e-7;
    std::string list;
    if (pair)
        list = fmt::format("    - {{position: [{}, 0, 10 d], velocity: [{}, 0, 0]}}\n"
                           "    - {{position: [{}, 0, 10 d], velocity: [{}, 0, 0]}}\n",
                           -5e-4 - gap / 2, v / 2, 5e-4 + gap / 2, -v / 2);
    else
        list = fmt::format("    - {{position: [0, 0, {}], velocity: [0, 0, {}]}}\n", 5e-4 + gap, -v);
    return test::scene(test::study_particles_yaml(0.8) + R"(funnel:
  diameter: 20 d
  orifice_diameter: 6 d
gravity: 0
time_step: 5.0e-7
precision: )" + precision_name(precision) + R"(
stages: [pour]
pour:
  mode: given
  particles:
)" + list);
}

constexpr Precision kModes[] = {Precision::Double, Precision::Mixed, Precision::Float};

// 1, 5 and 10 m/s (up to ten times the pour's impacts; 10 m/s leaves 3.8 steps per collision)
// between particles and on a wall at dt = 5e-7 s, over 8 entry phases each: every value stays
// finite, no energy is created (restitution <= 1), the overlap stays below 2 % of the radius
// (Hertz: 1.2 % at 10 m/s), and the restitution stays within 0.1 of the set 0.8.
TEST_P(HardCasesOnBackends, FastImpactsAtTheStudyTimeStepStayStable) {
    for (const Precision mode : kModes)
        for (const bool pair : {true, false})
            for (const Real v : {1.0, 5.0, 10.0}) {
                Real lo = 2, hi = 0, deepest = 0;
                for (int k = 0; k < 8; ++k) {
                    test::Engine e(fast_impact(pair, v, (k + 0.5) / 8, mode), true, kind());
                    bool touched = false;
                    for (int s = 0; s < 20000; ++s) {
                        e.advance(1);
                        const SimState st = e.state();
                        const ParticleStore& p = st.particles;
                        const Real overlap = pair ? 1e-3 - norm(p.position[1] - p.position[0]) : 5e-4 - p.position[0].z;
                        ASSERT_TRUE(std::isfinite(overlap) && std::isfinite(norm(p.velocity[0])));
                        deepest = std::max(deepest, overlap);
                        if (overlap > 0) touched = true;
                        else if (touched) {
                            const Real out = pair ? p.velocity[1].x - p.velocity[0].x : p.velocity[0].z;
                            lo = std::min(lo, out / v);
                            hi = std::max(hi, out / v);
                            break;
                        }
                    }
                    ASSERT_TRUE(touched);
                }
                SCOPED_TRACE(fmt::format("{} at {} m/s, precision {}", pair ? "pair" : "wall", v,
                                         precision_name(mode)));
                std::printf("%s, %s at %g m/s: restitution %.4f .. %.4f, deepest overlap %.3g R\n",
                            precision_name(mode), pair ? "pair" : "wall", v, lo, hi, deepest / 5e-4);
                EXPECT_LE(hi, 1.0) << "energy was created";
                EXPECT_GE(lo, 0.7);
                EXPECT_LE(hi, 0.9);
                EXPECT_LT(deepest, 0.02 * 5e-4);
            }
}

// A pile far too soft for its weight (E = 5 kPa): its contacts sink past 10 % of a radius and
// the watchdog stops the run, naming the limit and the particles.
TEST_P(HardCasesOnBackends, WatchdogStopsAContactThatGoesTooDeep) {
    for (const Precision mode : kModes) {
        SCOPED_TRACE(precision_name(mode));
        const SceneDesc pile = test::lattice_pile();
        const SceneDesc s = test::scene(
            std::string(pile.text).replace(pile.text.find("young_modulus: 0.7e9"), 20, "young_modulus: 5.0e3") +
            "\nprecision: " + precision_name(mode) + "\n");
        ReplicaRun run(s, make_backend(kind(), derive_features(s), make_sim_params(s)));
        try {
            run.run();
            FAIL() << "the soft pile ran to its end";
        } catch (const UnstableRun& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find("overlaps by"), std::string::npos) << msg;
            EXPECT_NE(msg.find("of a particle radius, beyond the limit 0.1"), std::string::npos) << msg;
            EXPECT_NE(msg.find("particle "), std::string::npos) << msg;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Backends, HardCasesOnBackends, ::testing::ValuesIn(test::compiled_backends()),
                         test::backend_test_name);

}  // namespace
