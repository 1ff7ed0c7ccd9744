// Precision modes (docs/architecture.md "Precision modes"): which arithmetic each mode really does, and the
// start-up check of whether a mode resolves the scene's overlaps (docs/model.md §6).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "model/features.hpp"
#include "model/precision_check.hpp"
#include "model/sim_params.hpp"
#include "physics/particle_forces.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

bool is_float_value(Real x) { return static_cast<Real>(static_cast<float>(x)) == x; }
bool is_float_value(Vec3 v) { return is_float_value(v.x) && is_float_value(v.y) && is_float_value(v.z); }

/// Two study spheres in contact at height z (the line of centres mostly along z), overlapping by
/// `overlap`, sliding past each other and spinning; returns the force on particle 0 and its stored history after one evaluation.
struct PairResult {
    Vec3 force, torque, history;
};
template <Precision P>
PairResult pair_contact(Real z, Real overlap) {
    const SceneDesc s = test::scene(test::study_particles_yaml(0.8) + "  count: 2\nfunnel:\n  diameter: 15 d\n  orifice_diameter: 3 d\n");
    const SimParams prm = make_sim_params(s);
    const Real r = 5e-4, m = s.particle_mass();
    const Vec3 x[2] = {{1e-3 / 3, 2e-4 / 7, z}, {1e-3 / 3 + (2 * r - overlap) * 0.6, 2e-4 / 7, z + (2 * r - overlap) * 0.8}};
    const Vec3 v[2] = {{0.1 / 3, -0.2 / 7, 0.01}, {-0.05, 0.03, 0}};
    const Vec3 w[2] = {{10.0 / 3, 0, 1}, {0, -20.0 / 7, 0}};
    const Real radius[2] = {r, r}, mass[2] = {m, m};
    const uint8_t active[2] = {1, 1};
    const int64_t id[2] = {0, 1};
    const int32_t partner[1] = {1};
    Vec3 history[1] = {{1e-9 / 3, -2e-9 / 7, 0}};
    const ParticleView p = test::view_of_arrays(x, v, w, radius, mass, active, id);
    const RowView row{partner, history, 0, 1, 1};
    Vec3 wall[kWallSlots] = {};
    const WallHistoryView walls{wall, 1};
    ForceParams fp = force_params(prm);
    fp.gravity = Vec3{};
    const ForceTorque ft = particle_forces<FeatureSet<true, false, P>>(fp, prm.funnel, false, p, 0, row, walls);
    return {ft.force, ft.torque, history[0]};
}

Real relative(Vec3 a, Vec3 b) { return norm(a - b) / norm(b); }

}  // namespace

// double is the reference; mixed and float compute the contact force in float, so force, torque
// and history hold float values and differ from double by float rounding only (1e-6 relative),
// at an overlap of 1e-6 m that float positions near the orifice resolve to 1e-3 of it.
TEST(Precision, ModesComputeInTheirScalar) {
    const auto d = pair_contact<Precision::Double>(2e-3, 1e-6);
    const auto m = pair_contact<Precision::Mixed>(2e-3, 1e-6);
    const auto f = pair_contact<Precision::Float>(2e-3, 1e-6);
    ASSERT_GT(norm(d.force), 0);
    EXPECT_FALSE(is_float_value(d.force)) << "the double path rounded to float";
    for (const auto& r : {m, f}) {
        EXPECT_TRUE(is_float_value(r.force));
        EXPECT_TRUE(is_float_value(r.torque));
        EXPECT_TRUE(is_float_value(r.history));
    }
    EXPECT_NE(m.force.x, d.force.x);
    EXPECT_LT(relative(m.force, d.force), 1e-5);
    EXPECT_LT(relative(m.torque, d.torque), 1e-5);
    EXPECT_LT(relative(m.history, d.history), 1e-5);
    EXPECT_LT(relative(f.force, d.force), 1e-3);  // the overlap itself is known to 1e-3 in float
}

// A resting contact overlaps 6.4e-10 m (docs/model.md §6). At 4 cm from the origin float positions
// are 3.7e-9 m apart, so float cannot see that overlap, while mixed keeps it in double and
// gets the double force to float rounding.
TEST(Precision, OnlyDoublePositionsResolveARestingContactFarFromTheOrigin) {
    const auto d = pair_contact<Precision::Double>(0.04, 6.4e-10);
    const auto m = pair_contact<Precision::Mixed>(0.04, 6.4e-10);
    const auto f = pair_contact<Precision::Float>(0.04, 6.4e-10);
    ASSERT_GT(norm(d.force), 0);
    EXPECT_LT(relative(m.force, d.force), 1e-5);
    EXPECT_GT(relative(f.force, d.force), 0.1) << "float resolved an overlap below its spacing";
}

// The start-up analysis of the study scene: the static and slow-impact overlaps of docs/model.md
// §6 (6.4e-10 m and 9.2e-8 m), the float spacing at the pour height (2^-28 m at 40-64 mm), and
// the verdicts: float cannot resolve the scene, mixed and double can, and the warning says why.
TEST(Precision, StartUpCheckComparesOverlapsWithThePositionSpacing) {
    const std::string base = test::study_particles_yaml(0.8) + "  count: 5000\nfunnel:\n  diameter: 15 d\n  orifice_diameter: 3 d\npour:\n  height: 45 d\n";
    const PrecisionAnalysis f = analyse_precision(test::scene(base + "precision: float\n"));
    EXPECT_NEAR(f.static_overlap, 6.4e-10, 0.05e-10);
    EXPECT_NEAR(f.slow_impact_overlap, 9.2e-8, 0.1e-8);
    EXPECT_DOUBLE_EQ(f.position_resolution, std::ldexp(1.0, -28));
    EXPECT_FALSE(f.resolved());
    const std::string warning = precision_warning(test::scene(base + "precision: float\n"));
    EXPECT_NE(warning.find("precision float"), std::string::npos) << warning;
    EXPECT_NE(warning.find("mixed or double"), std::string::npos) << warning;
    for (const char* mode : {"mixed", "double"}) {
        const SceneDesc s = test::scene(base + "precision: " + mode + "\n");
        EXPECT_TRUE(analyse_precision(s).resolved()) << mode;
        EXPECT_EQ(precision_warning(s), "") << mode;
    }
}

TEST(Precision, UnknownModeIsRefusedNamingTheKey) {
    try {
        test::scene(test::study_particles_yaml(0.8) + "  count: 5\nprecision: half\n");
        FAIL() << "precision: half was accepted";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("precision"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("double, mixed or float"), std::string::npos) << e.what();
    }
}

TEST(Precision, FeaturesCarryTheModeIntoTheDispatch) {
    const SceneDesc s = test::scene(test::study_particles_yaml(0.8) + "  count: 5\nprecision: mixed\n");
    const bool mixed_float_forces = dispatch_features(derive_features(s), [](auto fs) {
        using FS = decltype(fs);
        return FS::kPrecision == Precision::Mixed && std::is_same_v<typename FS::StateReal, double> &&
               std::is_same_v<typename FS::ForceReal, float>;
    });
    EXPECT_TRUE(mixed_float_forces);
}
