// Hertz-Mindlin force law against the formulas and numbers of docs/model.md §2-4.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "physics/hertz_mindlin.hpp"
#include "physics/material.hpp"

using namespace hopper;

namespace {
// The study material (docs/model.md §2): E = 70 GPa, nu = 0.25, e = 0.8, mu = 0.2.
PairMaterial study() { return make_pair_material(70e9, 0.25, 70e9, 0.25, 0.8, 0.2, false); }
constexpr Real kMass = 1.30900e-6, kRadius = 5e-4;
}  // namespace

TEST(Material, EffectivePropertiesOfTheStudy) {
    const PairMaterial m = study();
    EXPECT_NEAR(m.y_star, 3.7333e10, 1e6);       // docs/model.md table, section 2
    EXPECT_NEAR(m.g_star, 8.000e9, 1e5);
    EXPECT_NEAR(m.beta_abs, 0.070850, 2e-6);
    const PairMaterial rigid = make_pair_material(70e9, 0.25, INFINITY, 0.25, 0.8, 0.2, false);
    EXPECT_NEAR(rigid.y_star, 7.4667e10, 1e6);   // rigid wall doubles Y*
    EXPECT_NEAR(rigid.g_star, 1.6e10, 1e5);
}

TEST(HertzMindlin, StiffnessesAndForceAtTabulatedOverlaps) {
    // docs/model.md §3 table: pp delta = 1e-7 m and 1e-6 m, pw delta = 1e-7 m
    const PairMaterial m = study();
    const Real rs_pp = kRadius / 2, ms_pp = kMass / 2;
    HertzStiffness k = hertz_stiffness(m, rs_pp, 1e-7);
    EXPECT_NEAR(k.s_n, 3.733e5, 0.001e5);
    EXPECT_NEAR(k.k_n, 2.489e5, 0.001e5);
    EXPECT_NEAR(k.k_t, 3.20e5, 0.005e5);          // section 4: S_t = 3.20e5 N/m
    EXPECT_NEAR(hertz_damping(m, k.s_n, ms_pp), 0.0639, 0.0001);
    EXPECT_NEAR(hertz_damping(m, k.k_t, ms_pp), 0.0592, 0.0001);
    k = hertz_stiffness(m, rs_pp, 1e-6);
    EXPECT_NEAR(k.s_n, 1.181e6, 0.001e6);
    EXPECT_NEAR(hertz_damping(m, k.s_n, ms_pp), 0.114, 0.0005);
    k = hertz_stiffness(m, kRadius, 1e-7);
    EXPECT_NEAR(k.s_n, 5.280e5, 0.001e5);
    EXPECT_NEAR(hertz_damping(m, k.s_n, kMass), 0.108, 0.0005);

    // with no relative velocity the force is the elastic Hertz force (4/3) Y* sqrt(R*) d^1.5
    const ContactForce f = hertz_mindlin<false>(m, rs_pp, ms_pp, {0, 0, 1}, 1e-7, {}, {}, nullptr, 1e-7);
    EXPECT_NEAR(f.normal, 4.0 / 3.0 * m.y_star * std::sqrt(rs_pp) * std::pow(1e-7, 1.5), 1e-15);
    EXPECT_NEAR(f.normal, 2.49e-2, 0.005e-2);
}

TEST(HertzMindlin, DampingOpposesNormalVelocityAndClampRemovesTension) {
    PairMaterial m = study();
    const Real dn = 1e-8, rs = kRadius / 2, ms = kMass / 2;
    const Real elastic = hertz_stiffness(m, rs, dn).k_n * dn;
    // separating fast: vn > 0 makes the damping force attractive
    const ContactForce sep = hertz_mindlin<false>(m, rs, ms, {0, 0, 1}, dn, {0, 0, 1.0}, {}, nullptr, 1e-7);
    EXPECT_LT(sep.normal, 0);
    EXPECT_NEAR(sep.normal, elastic - hertz_damping(m, hertz_stiffness(m, rs, dn).s_n, ms) * 1.0, 1e-12);
    m.clamp_tensile = true;
    const ContactForce clamped = hertz_mindlin<false>(m, rs, ms, {0, 0, 1}, dn, {0, 0, 1.0}, {}, nullptr, 1e-7);
    EXPECT_EQ(clamped.normal, 0);
}

TEST(HertzMindlin, CoulombCapIsNeverExceeded) {
    const PairMaterial m = study();
    std::mt19937_64 gen(42);
    std::uniform_real_distribution<Real> u(-1, 1);
    int capped = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec3 n = [&] {
            Vec3 v{u(gen), u(gen), u(gen)};
            return (1 / norm(v)) * v;
        }();
        const Real dn = 1e-9 + 1e-6 * std::fabs(u(gen));
        Vec3 xi = 1e-6 * Vec3{u(gen), u(gen), u(gen)};
        const Vec3 vr = 0.5 * Vec3{u(gen), u(gen), u(gen)};
        const Vec3 arm_omega = 1e-4 * Vec3{u(gen), u(gen), u(gen)};
        const ContactForce f = hertz_mindlin<true>(m, kRadius / 2, kMass / 2, n, dn, vr, arm_omega, &xi, 5e-7);
        const Real cap = m.mu * std::max<Real>(f.normal, 0);
        ASSERT_LE(norm(f.tangential), cap * (1 + 1e-12) + 1e-300) << "trial " << trial;
        ASSERT_NEAR(dot(f.tangential, n), 0, 1e-12 * (norm(f.tangential) + 1e-30));
        ASSERT_NEAR(dot(xi, n), 0, 1e-12 * (norm(xi) + 1e-30));
        if (norm(f.tangential) > 0.999999 * cap) ++capped;
    }
    EXPECT_GT(capped, 1000);  // the trials really exercised the sliding branch
}

TEST(HertzMindlin, StickingSpringIsElasticMinusDashpot) {
    // a small tangential displacement far below the cap: F_t = -k_t xi - gamma_t v_t exactly
    const PairMaterial m = study();
    const Real dn = 1e-7, dt = 5e-7, rs = kRadius / 2, ms = kMass / 2;
    Vec3 xi{1e-10, 0, 0};
    const Vec3 vr{1e-5, 0, 0};
    const ContactForce f = hertz_mindlin<true>(m, rs, ms, {0, 0, 1}, dn, vr, {}, &xi, dt);
    const HertzStiffness k = hertz_stiffness(m, rs, dn);
    const Real gt = hertz_damping(m, k.k_t, ms);
    EXPECT_DOUBLE_EQ(xi.x, 1e-10 + 1e-5 * dt);
    EXPECT_NEAR(f.tangential.x, -k.k_t * xi.x - gt * 1e-5, 1e-18);
}
