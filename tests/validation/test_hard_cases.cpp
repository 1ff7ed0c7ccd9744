// Hard cases that must stay numerically stable (docs/validation.md, "Hard cases"): particles on the edges where
// two wall pieces meet, the overlap measure and the energy watchdog (the fast impacts and the
// overlap watchdog run on every backend: tests/backend/test_hard_cases_on_backends.cpp).
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "model/sim_params.hpp"
#include "physics/particle_forces.hpp"
#include "sim/replica_run.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

/// The wall force on one frictionless sphere at x (no partners, gravity off), in precision P.
template <bool kCone, Precision P>
Vec3 wall_force(const SimParams& prm, Vec3 x) {
    const Vec3 v{};
    const Real r = prm.max_radius, m = 1.309e-6;
    const uint8_t active = 1;
    const ParticleView p = test::view_of_arrays(&x, &v, nullptr, &r, &m, &active, nullptr);
    const RowView row{nullptr, nullptr, 0, 1, 0};
    const WallHistoryView wall{nullptr, 1};
    ForceParams fp = force_params(prm);
    fp.gravity = Vec3{};
    return particle_forces<FeatureSet<false, kCone, P>>(fp, prm.funnel, false, p, 0, row, wall).force;
}

/// Moves the sphere along a path in steps of 1/400 of the overlap `dip` it keeps with the
/// walls: the force must stay finite and change by less than 2 % of its largest value per step
/// (a Hertz force, F ~ delta^1.5, changes by 0.4 % per step at full overlap; a jump where one
/// wall piece hands over to the next would show as a change of order F).
template <bool kCone, Precision P>
void expect_continuous(const SimParams& prm, Vec3 from, Vec3 to, const char* what, Real dip = 1e-6) {
    SCOPED_TRACE(what);
    const int n = static_cast<int>(std::ceil(norm(to - from) / (dip / 400)));
    Vec3 last = wall_force<kCone, P>(prm, from);
    Real largest = norm(last), biggest_jump = 0;
    for (int k = 1; k <= n; ++k) {
        const Vec3 f = wall_force<kCone, P>(prm, from + (Real(k) / n) * (to - from));
        ASSERT_TRUE(std::isfinite(norm(f))) << "step " << k;
        biggest_jump = std::max(biggest_jump, norm(f - last));
        largest = std::max(largest, norm(f));
        last = f;
    }
    ASSERT_GT(largest, 0) << "the path never touched a wall";
    EXPECT_LT(biggest_jump, 0.02 * largest) << "largest step change " << biggest_jump << " N of " << largest << " N";
}

/// The junction paths of ForcesAreContinuousWhereWallPiecesMeet in precision P.
template <Precision P>
void expect_continuous_junctions() {
    SCOPED_TRACE(precision_name(P));
    const SceneDesc flat = test::scene(test::study_particles_yaml(0.8) + "  count: 10\nfunnel:\n  diameter: 15 d\n  orifice_diameter: 3 d\n  cone_angle: 0\n");
    const SimParams pf = make_sim_params(flat);
    const Real R = 5e-4, dip = 1e-6;  // overlap of the moving sphere [m]
    const Real ro = pf.funnel.orifice_radius, rc = pf.funnel.cylinder_radius;
    // across the orifice rim: from the flat face over the edge into the opening
    expect_continuous<false, P>(pf, {ro + 2 * R, 0, R - dip}, {ro - 0.5 * R, 0, R - dip}, "flat face onto the rim edge");
    // over the rim edge itself, sliding down around it
    expect_continuous<false, P>(pf, {ro + R, 0, R - dip}, {ro - R + dip, 0, -0.2 * R}, "around the rim edge");
    // into the corner between the cylinder and the bottom
    expect_continuous<false, P>(pf, {rc - 3 * R, 0, R - dip}, {rc - R + dip, 0, R - dip}, "along the floor into the corner");
    expect_continuous<false, P>(pf, {rc - R + dip, 0, 3 * R}, {rc - R + dip, 0, R - dip}, "down the wall into the corner");

    const SceneDesc cone = test::scene(test::study_particles_yaml(0.8) + "  count: 10\nfunnel:\n  diameter: 15 d\n  orifice_diameter: 3 d\n  cone_angle: 45\n");
    const SimParams pc = make_sim_params(cone);
    const Real c = std::cos(45 * M_PI / 180), s = std::sin(45 * M_PI / 180);
    const Real roc = pc.funnel.orifice_radius;
    // along the cone face (inward normal (-s, c)) down onto the orifice edge and past it
    const Real off = R - dip;
    expect_continuous<true, P>(pc, {roc + 3 * R * c - off * s, 0, 3 * R * s + off * c},
                            {roc - 0.5 * R, 0, off * c}, "cone face onto the orifice edge");
    // the cone's top meets the cylinder
    const Real top = pc.funnel.cone_top_z, rcc = pc.funnel.cylinder_radius;
    expect_continuous<true, P>(pc, {rcc - R + dip, 0, top + 3 * R}, {rcc - 3 * R * c - off * s, 0, top - 3 * R * s + off * c},
                            "cylinder wall onto the cone top");
}

}  // namespace

// every precision mode: float rounds the positions to 5e-10 m here, 1/2000 of the overlap
TEST(HardCases, ForcesAreContinuousWhereWallPiecesMeet) {
    expect_continuous_junctions<Precision::Double>();
    expect_continuous_junctions<Precision::Mixed>();
    expect_continuous_junctions<Precision::Float>();
}

TEST(HardCases, OverlapRatioSeesPairsAndWalls) {
    const SceneDesc s = test::scene(test::study_particles_yaml(0.8) + "  count: 10\nfunnel:\n  diameter: 15 d\n  orifice_diameter: 3 d\n");
    const SimParams prm = make_sim_params(s);
    const Real r = 5e-4, m = 1.309e-6;
    const Vec3 x[2] = {{4e-3, 0, 2e-3}, {4e-3 + 2 * r - 0.3 * r, 0, 2e-3}};  // 0.3 r pair overlap
    const Vec3 v[2] = {};
    const Real radius[2] = {r, r}, mass[2] = {m, m};
    const uint8_t active[2] = {1, 1};
    const int32_t partner[1] = {1};
    const ParticleView p = test::view_of_arrays(x, v, nullptr, radius, mass, active, nullptr);
    EXPECT_NEAR((max_overlap_ratio<FeatureSet<false, false>>(prm.funnel, true, p, 0, RowView{partner, nullptr, 0, 1, 1})),
                0.3, 1e-12);
    EXPECT_EQ((max_overlap_ratio<FeatureSet<false, false>>(prm.funnel, true, p, 0, RowView{partner, nullptr, 0, 1, 0})), 0)
        << "an unlisted pair is not a contact";
    const Vec3 low[1] = {{4e-3, 0, 0.8 * r}};  // 0.2 r into the floor
    const ParticleView q = test::view_of_arrays(low, v, nullptr, radius, mass, active, nullptr);
    EXPECT_NEAR((max_overlap_ratio<FeatureSet<false, false>>(prm.funnel, true, q, 0, RowView{nullptr, nullptr, 0, 1, 0})),
                0.2, 1e-12);
}

namespace {

/// The CPU backend with a fault: from step `from` on, every advance doubles every velocity
/// (energy from nowhere, as an unstable integrator would make).
class HeatingBackend final : public Backend {
public:
    HeatingBackend(std::unique_ptr<Backend> inner, int64_t from) : m_inner(std::move(inner)), m_from(from) {}
    std::string name() const override { return "heating cpu"; }
    void load(const SimState& s) override { m_inner->load(s); }
    void store(SimState& s) const override { m_inner->store(s); }
    void set_baffle(bool closed) override { m_inner->set_baffle(closed); }
    Observation observe() const override { return m_inner->observe(); }
    void advance(int64_t steps, StepCounters& c) override {
        m_inner->advance(steps, c);
        if (c.step < m_from) return;
        SimState s;
        m_inner->store(s);
        for (Vec3& v : s.particles.velocity) v = 2.0 * v;
        m_inner->load(s);
    }

private:
    std::unique_ptr<Backend> m_inner;
    int64_t m_from;
};

}  // namespace

// Energy growing in the closed, settling pile stops the run with the energies and the step
// (without the fault the same scene settles and clogs under the same watchdog: e2e tests).
TEST(HardCases, WatchdogStopsEnergyGrowthInTheSettlingPile) {
    const SceneDesc s = load_scene(HOPPER_SOURCE_DIR "/input/test_tiny_hopper.yaml");
    const SimParams prm = make_sim_params(s);
    // the pour ends near step 13,200: heat from step 20,000, well inside the settle stage
    ReplicaRun run(s, std::make_unique<HeatingBackend>(make_cpu_backend(derive_features(s), prm), 20000));
    try {
        run.run();
        FAIL() << "the heated pile ran to its end";
    } catch (const UnstableRun& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("energy of the closed pile grew"), std::string::npos) << msg;
        EXPECT_NE(msg.find("settle stage"), std::string::npos) << msg;
        EXPECT_EQ(run.stage().stage, Stage::Settle);
        std::printf("%s\n", msg.c_str());
    }
}
