// The rough floor (funnel.floor: rough): glued spheres of infinite mass on the flat bottom.
// An impact on one gives the Hertz sphere-sphere contact with m* = m (docs/model.md §3 and §6: R* =
// R/2, the restitution e); a grain in a pocket of three of them stays there, where on the
// smooth plane it rolls on (no rolling resistance: docs/validation.md V-14, V-16).
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>
#include <cstring>

#include "physics/material.hpp"
#include "physics/particle_forces.hpp"
#include "physics/timestep.hpp"
#include "scene/rough_floor.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

constexpr Real kMass = 1.30900e-6, kRadius = 5e-4, kD = 1e-3;

/// One study grain at `x` with velocity `v` over a floor of the study material in a 20 d funnel.
std::string grain_scene(const std::string& floor, Vec3 x, Vec3 v, Real gravity, Real dt) {
    return test::study_particles_yaml(0.8) + fmt::format(R"(funnel:
  diameter: 20 d
  orifice_diameter: 6 d
  floor: {}
gravity: {}
time_step: {}
stages: [pour]
pour:
  mode: given
  particles:
    - {{position: [{}, {}, {}], velocity: [{}, {}, {}]}}
)",
                                                         floor, gravity, dt, x.x, x.y, x.z, v.x, v.y, v.z);
}

/// The floor spheres of a state (they come first) are where the floor put them, at rest.
void expect_floor_glued(const SceneDesc& s, const ParticleStore& p) {
    const std::vector<Vec3> sites = rough_floor_sites(s);
    ASSERT_GE(p.size(), sites.size());
    for (std::size_t k = 0; k < sites.size(); ++k) {
        EXPECT_EQ(p.active[k], kFixedParticle) << "floor sphere " << k;
        EXPECT_EQ(0, std::memcmp(&p.position[k], &sites[k], sizeof(Vec3))) << "floor sphere " << k << " moved";
        EXPECT_EQ(norm(p.velocity[k]), 0) << "floor sphere " << k;
    }
}

}  // namespace

TEST(RoughFloor, SitesFormATouchingMonolayerClearOfTheOrifice) {
    const SceneDesc s = test::scene(grain_scene("rough", {0, 0, 5 * kD}, {}, 0, 1e-8));
    const std::vector<Vec3> sites = rough_floor_sites(s);
    // a hexagonal monolayer fills the ring r_o + r <= rho <= R0 - r at 2 / (sqrt(3) d^2)
    const Real ring = M_PI * (std::pow(10 * kD - kRadius, 2) - std::pow(3 * kD + kRadius, 2));
    EXPECT_NEAR(sites.size() / (ring * 2 / (std::sqrt(3.0) * kD * kD)), 1, 0.08);
    Real closest = 1e9;
    for (std::size_t a = 0; a < sites.size(); ++a) {
        const Real rho = std::hypot(sites[a].x, sites[a].y);
        EXPECT_GE(rho, 3 * kD + kRadius - 1e-15);  // no sphere overhangs the opening
        EXPECT_LE(rho + kRadius, 10 * kD);         // none crosses the cylinder
        EXPECT_EQ(sites[a].z, kRadius);            // resting on the bottom plane
        for (std::size_t b = 0; b < a; ++b) closest = std::min(closest, norm(sites[a] - sites[b]));
    }
    EXPECT_NEAR(closest, kD, 1e-12);  // neighbours touch, none overlap
    EXPECT_TRUE(rough_floor_sites(test::scene(grain_scene("smooth", {0, 0, 5 * kD}, {}, 0, 1e-8))).empty());
}

// A grain falling head-on onto a glued sphere: the Hertz contact of two equal spheres (R* = R/2)
// with the grain's own mass as m* (the glued one does not move), e = 0.8 exactly without the
// tensile clamp (0.5 %), delta_max x0.918 and t_c x1.025 of the elastic values (as
// test_impacts.cpp HeadOnDampedGivesTheSetRestitution). Damping the contact with a free
// sphere's m* = m/2 would bounce the grain back above e, from a deeper overlap.
TEST(RoughFloor, ImpactOnAGluedSphereIsAHertzContactWithTheGrainsMass) {
    const Real y_star = effective_young(70e9, 0.25, 70e9, 0.25);
    for (const Real v : {0.1, 1.0}) {
        SCOPED_TRACE(fmt::format("{} m/s", v));
        // straight above the floor sphere at (4 d, 0, r)
        const SceneDesc s = test::scene(grain_scene("rough", {4 * kD, 0, 1.5 * kD + 1e-7}, {0, 0, -v}, 0, 1e-8));
        const std::size_t grain = rough_floor_sites(s).size();
        const Vec3 site{4 * kD, 0, kRadius};
        test::Engine e(s);
        bool touched = false;
        int64_t contact_steps = 0;
        Real deepest = 0;
        Vec3 after{};
        for (int64_t k = 0; k < 200000 && (!touched || contact_steps == 0 || after.z == 0); ++k) {
            e.advance(1);
            const SimState st = e.state();
            const Real overlap = 2 * kRadius - norm(st.particles.position[grain] - site);
            if (overlap > 0) {
                touched = true;
                ++contact_steps;
                deepest = std::max(deepest, overlap);
            } else if (touched) {
                after = st.particles.velocity[grain];
                expect_floor_glued(s, st.particles);
                break;
            }
        }
        ASSERT_TRUE(touched);
        EXPECT_NEAR(after.z / v, 0.8, 0.8 * 0.005);
        EXPECT_NEAR(std::hypot(after.x, after.y), 0, 1e-12 * v);  // head-on: no sideways kick
        EXPECT_NEAR(deepest / hertz_max_overlap(kMass, kRadius / 2, y_star, v), 0.918, 0.01);
        EXPECT_NEAR(contact_steps * 1e-8 / hertz_contact_time(kMass, kRadius / 2, y_star, v), 1.025, 0.01);
    }
}

// A grain dropped with a sideways speed over a pocket of three floor spheres settles in it, at
// the pocket's height r + d sqrt(2/3) above the plane; on the smooth plane the same grain rolls
// away (5/7 of its sliding speed, docs/validation.md V-14), which is why a heap needs the rough floor.
TEST(RoughFloor, AGrainStaysInAPocketWhereThePlaneLetsItRoll) {
    const Real row = kD * std::sqrt(3.0) / 2;
    const Vec3 pocket{4.5 * kD, row / 3, kRadius + kD * std::sqrt(2.0 / 3.0)};
    const Vec3 v{0.02, 0, 0};
    const int64_t steps = 200000;  // 0.1 s at the study's dt
    const SceneDesc rough = test::scene(grain_scene("rough", pocket + Vec3{0, 0, 0.05 * kD}, v, 9.81, 5e-7));
    test::Engine e(rough);
    e.advance(steps);
    const SimState st = e.state();
    expect_floor_glued(rough, st.particles);
    const std::size_t grain = rough_floor_sites(rough).size();
    const Vec3 x = st.particles.position[grain];
    EXPECT_LT(std::hypot(x.x - pocket.x, x.y - pocket.y), 0.02 * kD);
    EXPECT_NEAR(x.z, pocket.z, 1e-3 * kD);  // the three Hertz overlaps under its weight: ~1e-8 m
    EXPECT_LT(norm(st.particles.velocity[grain]), 1e-4);

    // on the plane it starts resting (a dropped grain would bounce for most of the 0.1 s)
    const SceneDesc smooth = test::scene(grain_scene("smooth", {pocket.x, pocket.y, kRadius + 1e-9}, v, 9.81, 5e-7));
    test::Engine plane(smooth);
    plane.advance(steps);
    const SimState sp = plane.state();
    EXPECT_GT(sp.particles.position[0].x - pocket.x, 1.0 * kD);  // rolled on
    EXPECT_NEAR(sp.particles.velocity[0].x, 5.0 / 7.0 * v.x, 0.02 * v.x);
}

// The floor enters with the first batch as ids 0 .. F-1; the grains' random numbers are keyed
// by their index among the grains, so the study's layered pour is the same grain for grain.
TEST(RoughFloor, GrainsPourAsOnTheSmoothFloor) {
    const std::string base = test::study_particles_yaml(0.8) + R"(  count: 400
funnel:
  diameter: 15 d
  orifice_diameter: 3 d
  floor: FLOOR
pour:
  height: 45 d
  seed: 3
)";
    auto with = [&](const std::string& floor) {
        std::string y = base;
        return test::scene(y.replace(y.find("FLOOR"), 5, floor));
    };
    const SceneDesc rough = with("rough"), smooth = with("smooth");
    const PourPlan a = Pourer(rough, 7).plan(), b = Pourer(smooth, 7).plan();
    const std::size_t floor = rough_floor_sites(rough).size();
    ASSERT_GT(floor, 100u);
    ASSERT_EQ(a.particles.size(), floor + b.particles.size());
    ASSERT_EQ(a.layers(), b.layers());
    EXPECT_EQ(a.layer_end[0], static_cast<int64_t>(floor) + b.layer_end[0]);  // with the first layer
    for (std::size_t k = 0; k < a.particles.size(); ++k) {
        EXPECT_EQ(a.particles.id[k], static_cast<int64_t>(k));
        EXPECT_EQ(a.particles.active[k], k < floor ? kFixedParticle : kMovingParticle);
    }
    for (std::size_t k = 0; k < b.particles.size(); ++k) {
        EXPECT_EQ(0, std::memcmp(&a.particles.position[floor + k], &b.particles.position[k], sizeof(Vec3)));
        EXPECT_EQ(0, std::memcmp(&a.particles.velocity[floor + k], &b.particles.velocity[k], sizeof(Vec3)));
    }
}
