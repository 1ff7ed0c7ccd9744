// Contact mechanics of the study sphere through the engine (docs/validation.md V-10, V-12, V-13,
// V-14): sliding oblique impacts, Hertz and Mindlin oscillation periods, conservation of
// momentum and angular momentum, sliding-to-rolling on a plane.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>

#include "physics/integration.hpp"
#include "physics/material.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

constexpr Real kR = 5e-4, kMass = 1.30900e-6, kG = 9.81;

/// One study sphere in a wide funnel whose orifice (90 d) is closed by the baffle z = 0.
std::string sphere_scene(const std::string& particle, Real restitution, Real dt, Real gravity) {
    return test::study_particles_yaml(restitution) + fmt::format(R"(funnel:
  diameter: 100 d
  orifice_diameter: 90 d
gravity: {1}
time_step: {0}
stages: [pour]
pour:
  mode: given
  particles:
    - {2}
)",
                       dt, gravity, particle);
}

/// Static overlap of the sphere resting on a same-material plane (docs/validation.md V-12).
Real static_overlap() {
    const Real y_star = effective_young(70e9, 0.25, 70e9, 0.25);
    return std::pow(kMass * kG / (4.0 / 3.0 * y_star * std::sqrt(kR)), 2.0 / 3.0);
}

}  // namespace

TEST(ContactMechanics, StaticOverlapOfARestingSphere) {
    EXPECT_NEAR(static_overlap(), 5.106e-10, 0.002e-10);  // docs/validation.md V-12
}

// V-10: sliding oblique impact, psi2 = psi1 - 7 and R omega' = 2.5 mu (1 + e) V_n, at the
// production dt (section B) and at a fine one.
TEST(ContactMechanics, SlidingObliqueImpactFollowsTheRigidBodyLaw) {
    const Real mu = 0.2, vn = 0.5;
    for (const Real e : {1.0, 0.8}) {
        for (const Real dt : {5e-7, 5e-8}) {
            for (const Real psi1 : {10.0, 15.0}) {
                SCOPED_TRACE(fmt::format("e = {}, dt = {}, psi1 = {}", e, dt, psi1));
                const Real vt = psi1 * mu * (1 + e) * vn / 2;
                const std::string p = fmt::format("{{position: [-40 d, 0, {}], velocity: [{}, 0, {}]}}",
                                                  kR + 1e-7, vt, -vn);
                test::Engine eng(test::scene(sphere_scene(p, e, dt, 0)));
                while (eng.state().particles.position[0].z < kR + 2e-7 ||
                       eng.state().particles.velocity[0].z < 0)
                    eng.advance(10);
                const ParticleStore pp = eng.state().particles;
                const Real vn_out = pp.velocity[0].z;
                const Real v_contact = pp.velocity[0].x - kR * pp.omega[0].y;  // slip after
                const Real psi2 = 2 * v_contact / (mu * (1 + e) * vn);
                // the normal rebound itself carries the V-09 spread at the production dt
                const Real tol = dt > 1e-7 ? 0.02 : 0.005;
                EXPECT_NEAR(vn_out / vn, e, tol);
                EXPECT_NEAR(psi2, psi1 - 7, tol * psi1);
                // sliding: the tangential impulse is mu times the normal one, m (vn + vn_out)
                EXPECT_NEAR(kR * pp.omega[0].y, 2.5 * mu * (vn + vn_out), 0.01 * 2.5 * mu * (1 + e) * vn);
                EXPECT_NEAR(kR * pp.omega[0].y, 2.5 * mu * (1 + e) * vn, tol * 2.5 * mu * (1 + e) * vn);
            }
        }
    }
}

// V-12: a sphere resting on a plane (e = 1), kicked normally or tangentially, oscillates with
// T_n = 2 pi sqrt(m / S_n) = 37.01 us and T_t = 2 pi sqrt(2 m / (7 k_t)) = 21.37 us; T_t / T_n =
// 1/sqrt(3) for nu = 0.25. +-1 % at dt = 5e-7.
TEST(ContactMechanics, NormalAndTangentialOscillationPeriods) {
    const Real z0 = kR - static_overlap(), dt = 5e-7;
    auto period = [&](bool tangential) {
        const std::string p = tangential
            ? fmt::format("{{position: [0, 0, {:.17g}], velocity: [5.0e-6, 0, 0]}}", z0)
            : fmt::format("{{position: [0, 0, {:.17g}], velocity: [0, 0, 5.0e-6]}}", z0);
        test::Engine eng(test::scene(sphere_scene(p, 1.0, dt, kG)));
        // the signal: the normal velocity, or the stored tangential spring of the bottom plane
        // (floor and closed baffle are one surface)
        auto signal = [&](const ParticleStore& s) {
            return tangential ? s.wall_history[kWallBottom].x : s.velocity[0].z;
        };
        Real prev = signal(eng.state().particles), first = -1, last = -1;
        int crossings = 0;
        for (int step = 1; step <= 4000; ++step) {
            eng.advance(1);
            const Real now = signal(eng.state().particles);
            if ((prev < 0) != (now < 0) && prev != 0) {
                const Real t = (step - 1 + prev / (prev - now)) * dt;  // linear interpolation
                if (first < 0) first = t;
                last = t;
                ++crossings;
            }
            prev = now;
        }
        EXPECT_GT(crossings, 20);
        return 2 * (last - first) / (crossings - 1);
    };
    const Real tn = period(false), tt = period(true);
    EXPECT_NEAR(tn, 37.01e-6, 0.01 * 37.01e-6);
    EXPECT_NEAR(tt, 21.37e-6, 0.01 * 21.37e-6);
    EXPECT_NEAR(tt / tn, 1 / std::sqrt(3.0), 0.01 / std::sqrt(3.0));
}

// V-13: oblique, spinning particle-particle collisions conserve linear momentum and angular
// momentum sum(x x m v + I omega) to round-off (the torque arms sum to the centre distance).
TEST(ContactMechanics, CollisionsConserveMomentumAndAngularMomentum) {
    for (const Real e : {0.8, 1.0}) {
        const std::string two = fmt::format(
            "{{position: [{}, 0, 10 d], velocity: [0.5, 0.1, 0.05], angular_velocity: [10, -20, 30]}}\n"
            "    - {{position: [{}, 3.0e-4, 10 d], velocity: [-0.5, 0, 0], angular_velocity: [-5, 5, 0]}}",
            -kR - 1e-7, kR + 1e-7);
        test::Engine eng(test::scene(sphere_scene(two, e, 5e-7, 0)));
        auto momenta = [&](Vec3& p, Vec3& l, Real& scale) {
            const ParticleStore s = eng.state().particles;
            p = l = {};
            scale = 0;
            for (std::size_t i = 0; i < s.size(); ++i) {
                const Real inertia = sphere_inertia(s.mass[i], s.radius[i]);
                p += s.mass[i] * s.velocity[i];
                l += cross(s.position[i], s.mass[i] * s.velocity[i]) + inertia * s.omega[i];
                scale += norm(s.position[i]) * s.mass[i] * norm(s.velocity[i]) + inertia * norm(s.omega[i]);
            }
        };
        Vec3 p0, l0, p1, l1;
        Real scale;
        momenta(p0, l0, scale);
        eng.advance(400);  // approach, contact (~6 steps) and separation
        momenta(p1, l1, scale);
        const SimState st = eng.state();
        EXPECT_NE(st.particles.omega[0].z, 30.0) << "the spheres did collide";
        EXPECT_LT(norm(p1 - p0), 1e-12 * kMass * 1.0);
        EXPECT_LT(norm(l1 - l0), 1e-12 * scale);
    }
}

// V-14: launched along a plane at v0 = 0.5 m/s without spin, the sphere slides for
// t = 2 v0 / (7 mu g) = 72.81 ms, decelerating at mu g, then rolls at (5/7) v0 = 0.3571 m/s.
TEST(ContactMechanics, SlidingTurnsIntoRollingOnAPlane) {
    const Real v0 = 0.5, mu = 0.2, dt = 5e-7;
    const std::string p = fmt::format("{{position: [-35 d, 0, {:.17g}], velocity: [{}, 0, 0]}}",
                                      kR - static_overlap(), v0);
    test::Engine eng(test::scene(sphere_scene(p, 0.8, dt, kG)));
    Real t_roll = -1;
    for (int k = 1; k <= 1800; ++k) {  // 90 ms in 50 us samples
        eng.advance(100);
        const ParticleStore s = eng.state().particles;
        const Real t = k * 100 * dt;
        const Real slip = s.velocity[0].x - kR * s.omega[0].y;
        if (std::fabs(t - 0.030) < 1e-9) {
            EXPECT_NEAR(s.velocity[0].x, v0 - mu * kG * 0.030, 0.005 * v0);
        }
        if (t_roll < 0 && slip < 1e-3 * v0) t_roll = t;
        if (t_roll > 0 && t > t_roll + 0.001) {
            EXPECT_LT(std::fabs(slip), 1e-5) << "creep at t = " << t;
        }
    }
    const ParticleStore s = eng.state().particles;
    EXPECT_NEAR(t_roll, 2 * v0 / (7 * mu * kG), 0.01 * 72.81e-3);
    EXPECT_NEAR(s.velocity[0].x, 5.0 / 7.0 * v0, 0.01 * 0.3571);
    EXPECT_NEAR(s.omega[0].y * kR, s.velocity[0].x, 1e-5);
}

namespace {

/// One sphere thrown at the cylinder wall (radial speed 0.5 m/s outward, vertical vz, no
/// gravity), the wall's surface sliding up at wall_speed; its velocity and spin after 1 ms
/// (in, bounced and away from the wall).
std::pair<Vec3, Vec3> cylinder_bounce(Real vz, Real wall_speed) {
    const SceneDesc s = test::scene(test::study_particles_yaml(0.8) + fmt::format(R"(funnel:
  diameter: 15 d
  orifice_diameter: 3 d
  cylinder_wall_speed: {}
gravity: 0
time_step: 5.0e-8
stages: [pour]
pour:
  mode: given
  particles:
    - {{position: [6.99 d, 0, 20 d], velocity: [0.5, 0, {}]}}
)", wall_speed, vz));
    test::Engine e(s);
    e.advance(20000);
    const ParticleStore p = e.state().particles;
    return {p.velocity[0], p.omega[0]};
}

}  // namespace

// The cylinder wall's friction on a sphere that hits it moving down: the tangential impulse
// points up (it slows the downward slip) and spins the sphere so that its contact point rolls
// down the wall; in gross sliding the impulse is mu times the normal one (rigid-body law).
TEST(ContactMechanics, CylinderWallFrictionOpposesTheSlip) {
    const Real vr = 0.5, vz = -2.0, mu = 0.2, R = 0.5e-3;
    const auto [v, w] = cylinder_bounce(vz, 0);
    ASSERT_LT(v.x, 0) << "no rebound";
    const Real jn = vr - v.x;  // normal impulse per mass (inward)
    const Real jt = v.z - vz;  // tangential impulse per mass, up > 0
    EXPECT_GT(jt, 0) << "the wall's friction pushed the sliding sphere down";
    EXPECT_NEAR(jt / jn, mu, 0.01 * mu) << "gross sliding: J_t = mu J_n";
    // torque -c n x F_t with n = -x (wall to sphere), F_t up: omega_y = 5 J_t / (2 R) < 0 ...
    // the contact point (at +R x) then moves down, with the slip
    EXPECT_NEAR(w.y, -2.5 * jt / R, 0.02 * 2.5 * jt / R);
}

// A cylinder wall whose surface slides up at u acts on a sphere as a still wall on the same
// sphere moving u slower (Galilean invariance of the contact law): the same bounce, the same
// impulse and spin, the vertical velocity shifted by u. This is what the Janssen check relies on.
TEST(ContactMechanics, SlidingCylinderWallActsAsTheStillWallInTheWallsFrame) {
    const Real u = 0.5;
    const auto [v_still, w_still] = cylinder_bounce(-u, 0);
    const auto [v_slide, w_slide] = cylinder_bounce(0, u);
    ASSERT_LT(v_still.x, 0) << "no rebound";
    EXPECT_GT(v_still.z + u, 0.01) << "the still wall gave no friction impulse";
    EXPECT_NEAR(v_slide.x, v_still.x, 1e-12);
    EXPECT_NEAR(v_slide.z, v_still.z + u, 1e-12);
    EXPECT_NEAR(w_slide.y, w_still.y, 1e-9 * std::abs(w_still.y));
}
