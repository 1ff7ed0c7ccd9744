// Single impacts through the whole engine (scene -> CPU backend -> velocity Verlet) against
// the analytic Hertz results (docs/model.md §3 and §6; docs/validation.md V-03, V-04, V-09).
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>

#include "physics/material.hpp"
#include "physics/timestep.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

struct ImpactOutcome {
    Real max_overlap = 0;
    Real contact_time = 0;
    Vec3 velocity_after{};   ///< of particle 0 (pw) or relative velocity 1 - 0 (pp)
    Vec3 omega_after{};      ///< of particle 0
};

/// Steps the engine until the bodies have touched and separated again.
ImpactOutcome run_impact(const SceneDesc& scene, bool pair) {
    test::Engine e(scene);
    ImpactOutcome out;
    bool touched = false;
    int64_t contact_steps = 0;
    for (int64_t s = 0; s < 2000000; ++s) {
        e.advance(1);
        const SimState st = e.state();
        const ParticleStore& p = st.particles;
        const Real overlap = pair ? p.radius[0] + p.radius[1] - norm(p.position[1] - p.position[0])
                                  : p.radius[0] - p.position[0].z;  // onto the baffle z = 0
        if (overlap > 0) {
            touched = true;
            ++contact_steps;
            out.max_overlap = std::max(out.max_overlap, overlap);
        } else if (touched) {
            out.contact_time = contact_steps * scene.time_step;
            out.velocity_after = pair ? p.velocity[1] - p.velocity[0] : p.velocity[0];
            if (p.rotation) out.omega_after = p.omega[0];
            return out;
        }
    }
    ADD_FAILURE() << "the impact never ended";
    return out;
}

/// Two study spheres meeting head-on at relative speed v (no gravity), or one falling onto the
/// baffle plane (pair = false). Study material unless given.
std::string impact_scene(bool pair, Real v, Real restitution, Real dt, bool clamp = false) {
    const Real gap = 1e-7;
    std::string particles;
    if (pair)
        particles = fmt::format("    - {{position: [{}, 0, 10 d], velocity: [{}, 0, 0]}}\n"
                                "    - {{position: [{}, 0, 10 d], velocity: [{}, 0, 0]}}\n",
                                -5e-4 - gap, v / 2, 5e-4 + gap, -v / 2);
    else
        particles = fmt::format("    - {{position: [0, 0, {}], velocity: [0, 0, {}]}}\n", 5e-4 + gap, -v);
    return test::study_particles_yaml(restitution) + fmt::format(R"(funnel:
  diameter: 20 d
  orifice_diameter: 6 d
contact:
  clamp_tensile: {2}
gravity: 0
time_step: {0}
stages: [pour]
pour:
  mode: given
  particles:
{1})",
                       dt, particles, clamp ? "true" : "false");
}

constexpr Real kMass = 1.30900e-6, kRadius = 5e-4;

}  // namespace

// docs/model.md §6 / docs/validation.md V-09: elastic maximum overlap and contact time within 1 %.
TEST(Impact, HeadOnElasticReachesHertzOverlapAndContactTime) {
    const Real y_star = effective_young(70e9, 0.25, 70e9, 0.25);
    for (const bool pair : {true, false}) {
        for (const Real v : {0.1, 1.0}) {
            const ImpactOutcome o = run_impact(test::scene(impact_scene(pair, v, 1.0, 1e-8)), pair);
            const Real ms = pair ? kMass / 2 : kMass, rs = pair ? kRadius / 2 : kRadius;
            const Real dmax = hertz_max_overlap(ms, rs, y_star, v);
            const Real tc = hertz_contact_time(ms, rs, y_star, v);
            SCOPED_TRACE(fmt::format("{} at {} m/s", pair ? "pp" : "pw", v));
            EXPECT_NEAR(o.max_overlap / dmax, 1, 0.01);
            EXPECT_NEAR(o.contact_time / tc, 1, 0.01);
            // the tabulated values of docs/validation.md V-09
            if (pair && v == 1.0) {
                EXPECT_NEAR(dmax, 1.016e-6, 0.001e-6);
            }
            if (!pair && v == 0.1) {
                EXPECT_NEAR(tc, 5.442e-6, 0.002e-6);
            }
            const Real rebound = pair ? o.velocity_after.x : o.velocity_after.z;
            EXPECT_NEAR(rebound / v, 1, 1e-3);  // e = 1 gives back the impact speed
        }
    }
}

// docs/model.md §3 and 3.2: the 2 sqrt(5/6) damping reproduces e = 0.8 exactly without the tensile
// clamp (0.5 % allowed) and gives 0.8081 with it; delta_max x0.918 and t_c x1.025 of elastic.
TEST(Impact, HeadOnDampedGivesTheSetRestitution) {
    const Real y_star = effective_young(70e9, 0.25, 70e9, 0.25);
    for (const bool pair : {true, false}) {
        for (const Real v : {0.1, 1.0}) {
            SCOPED_TRACE(fmt::format("{} at {} m/s", pair ? "pp" : "pw", v));
            const ImpactOutcome o = run_impact(test::scene(impact_scene(pair, v, 0.8, 1e-8)), pair);
            const Real rebound = pair ? o.velocity_after.x : o.velocity_after.z;
            EXPECT_NEAR(rebound / v, 0.8, 0.8 * 0.005);
            const Real ms = pair ? kMass / 2 : kMass, rs = pair ? kRadius / 2 : kRadius;
            EXPECT_NEAR(o.max_overlap / hertz_max_overlap(ms, rs, y_star, v), 0.918, 0.01);
            EXPECT_NEAR(o.contact_time / hertz_contact_time(ms, rs, y_star, v), 1.025, 0.01);
            const ImpactOutcome c = run_impact(test::scene(impact_scene(pair, v, 0.8, 1e-8, true)), pair);
            const Real clamped = pair ? c.velocity_after.x : c.velocity_after.z;
            EXPECT_NEAR(clamped / v, 0.8081, 0.8081 * 0.005);
        }
    }
}

// docs/validation.md V-09: at the study's dt = 5e-7 s the restitution over entry phases stays in
// the computed band and its mean within 0.003 of 0.8.
TEST(Impact, StudyTimeStepRestitutionBand) {
    for (const bool pair : {true, false}) {
        Real sum = 0, lo = 1, hi = 0;
        const int phases = 20;
        for (int k = 0; k < phases; ++k) {
            const Real v = 1.0, dt = 5e-7;
            std::string yaml = impact_scene(pair, v, 0.8, dt);
            // randomise the entry phase: shift the start gap by a fraction of v dt
            const Real shift = (k + 0.5) / phases * v * dt;
            const std::string from = pair ? fmt::format("{}", 5e-4 + 1e-7) : fmt::format("{}", 5e-4 + 1e-7);
            yaml.replace(yaml.rfind(from), from.size(), fmt::format("{}", 5e-4 + 1e-7 + shift));
            const ImpactOutcome o = run_impact(test::scene(yaml), pair);
            const Real e = (pair ? o.velocity_after.x : o.velocity_after.z) / v;
            sum += e;
            lo = std::min(lo, e);
            hi = std::max(hi, e);
        }
        SCOPED_TRACE(pair ? "pp 1 m/s" : "pw 1 m/s");
        EXPECT_NEAR(sum / phases, 0.800, 0.003);
        EXPECT_GE(lo, pair ? 0.787 - 0.002 : 0.788 - 0.002);
        EXPECT_LE(hi, pair ? 0.835 + 0.002 : 0.827 + 0.002);
    }
}

namespace {
// docs/validation.md V-04: Al oxide sphere (R = 2.5 mm) at 3.9 m/s onto a rigid plane, e = 0.98,
// mu = 0.092, incidence theta from the normal.
std::string oblique_scene(Real theta_deg) {
    const Real v = 3.9, t = theta_deg * M_PI / 180;
    return fmt::format(R"(particles:
  diameter: 5.0e-3
  density: 4000
  young_modulus: 380.0e9
  poisson_ratio: 0.23
  friction: 0.092
  restitution: 0.98
walls:
  young_modulus: inf
  poisson_ratio: 0.23
  friction: 0.092
  restitution: 0.98
funnel:
  diameter: 20 d
  orifice_diameter: 6 d
gravity: 0
time_step: 2.0e-8
stages: [pour]
pour:
  mode: given
  particles:
    - {{position: [0, 0, 2.5001e-3], velocity: [{}, 0, {}]}}
)",
                       v * std::sin(t), -v * std::cos(t));
}
}  // namespace

TEST(Impact, ObliqueOnAPlaneSlidingRegimeIsAnalytic) {
    const Real mu = 0.092, e = 0.98, v = 3.9, r = 2.5e-3;
    for (const Real theta : {40.0, 45.0, 60.0, 80.0}) {
        SCOPED_TRACE(fmt::format("theta = {} deg", theta));
        const Real t = theta * M_PI / 180;
        const ImpactOutcome o = run_impact(test::scene(oblique_scene(theta)), false);
        const Real et = o.velocity_after.x / (v * std::sin(t));
        EXPECT_NEAR(et, 1 - mu * (1 + e) / std::tan(t), 0.01 * et);
        const Real spin = 5 * mu * (1 + e) * v * std::cos(t) / (2 * r);
        EXPECT_NEAR(std::fabs(o.omega_after.y), spin, 0.01 * spin);
        EXPECT_GT(o.omega_after.y, 0);  // moving along +x on the floor spins about +y
    }
}

TEST(Impact, ObliqueOnAPlaneStickRegimeShowsTangentialCompliance) {
    // digitized reference of docs/validation.md V-04 (+-5 %); rigid rolling would give 5/7 = 0.714
    const struct { Real theta, et; } ref[] = {{15.0, 0.624}, {20.1, 0.616}, {25.0, 0.634}};
    for (const auto& c : ref) {
        SCOPED_TRACE(fmt::format("theta = {} deg", c.theta));
        const ImpactOutcome o = run_impact(test::scene(oblique_scene(c.theta)), false);
        const Real et = o.velocity_after.x / (3.9 * std::sin(c.theta * M_PI / 180));
        EXPECT_NEAR(et, c.et, 0.05 * c.et);
    }
}
