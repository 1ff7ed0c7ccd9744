// The closed baffle covers the orifice and nothing else (docs/model.md §5.1): a
// grain on a flat bottom has one bottom contact wherever it rests, the force is continuous as
// it slides across the rim circle, opening disturbs no floor contact, and on a cone the
// baffle is the orifice disc meeting the face in a concave corner.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>

#include "physics/material.hpp"
#include "physics/particle_forces.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

constexpr Real kR = 5e-4, kG = 9.81;
const Real kMass = 2500 * 4.0 / 3.0 * M_PI * kR * kR * kR;

/// One study sphere (e = 0.8, mu = 0.2) in the study funnel (15 d, orifice 3 d), baffle
/// closed; `cone` adds a cone angle.
std::string one_sphere(Vec3 position, Real dt, Real cone_deg = 0) {
    return test::study_particles_yaml(0.8) + fmt::format(R"(funnel:
  diameter: 15 d
  orifice_diameter: 3 d
  cone_angle: {}
gravity: {}
time_step: {}
stages: [pour]
pour:
  mode: given
  particles:
    - {{position: [{:.17g}, {:.17g}, {:.17g}]}}
)", cone_deg, kG, dt, position.x, position.y, position.z);
}

/// Single-contact Hertz overlap of the sphere resting on a same-material plane:
/// delta = (3 m g / (4 E* sqrt(R)))^(2/3) (docs/model.md §3).
Real single_contact_overlap() {
    const Real y_star = effective_young(70e9, 0.25, 70e9, 0.25);
    return std::pow(3 * kMass * kG / (4 * y_star * std::sqrt(kR)), 2.0 / 3.0);
}

/// The sphere's wall force at state `p` (all wall terms, on a copy of its histories so that
/// evaluating changes nothing), and how many walls touch it.
template <class FS>
std::pair<Vec3, int> wall_force(const SimParams& prm, const ParticleStore& p, bool baffle_closed) {
    Vec3 hist[kWallSlots];
    for (int s = 0; s < kWallSlots; ++s) hist[s] = p.wall_history[s];
    const ParticleView view = view_of(p, true);
    Vec3 f{};
    int touching = 0;
    for (int s = 0; s < kWallTerms; ++s) {
        const Contribution c = wall_term<FS>(force_params(prm), prm.funnel, baffle_closed, view, 0,
                                             WallHistoryView{hist, 1}, s);
        if (!c.touching) continue;
        f += c.force;
        ++touching;
    }
    return {f, touching};
}

}  // namespace

// Dropped from rest 1 d above the floor, far from the orifice: it rebounds with the material's
// e (a floor plus a baffle contact in parallel would give about 0.73). Fine dt, so the
// integration error stays well below the 0.5 % band.
TEST(Baffle, FloorImpactHasTheMaterialsRestitution) {
    const Real dt = 5e-8;
    test::Engine eng(test::scene(one_sphere({5e-3, 0, kR + 1e-3}, dt)));
    Real v_in = 0, v_out = 0;
    bool in_contact = false;
    for (int step = 0; step < 600000 && v_out == 0; ++step) {
        const Vec3 v_before = eng.state().particles.velocity[0];
        eng.advance(1);
        const ParticleStore p = eng.state().particles;
        const bool touching = p.position[0].z < kR;
        if (touching && !in_contact) v_in = -v_before.z;
        if (!touching && in_contact) v_out = p.velocity[0].z;
        in_contact = touching;
    }
    ASSERT_GT(v_in, 0.1) << "no impact";
    ASSERT_GT(v_out, 0) << "no rebound";
    EXPECT_NEAR(v_out / v_in, 0.8, 0.005 * 0.8);
}

// At rest on the floor far from the orifice, on the closed baffle over the orifice, and with
// its centre exactly on the rim circle: the one contact's Hertz overlap, within 1 %.
TEST(Baffle, RestingSphereHasTheSingleContactOverlapEverywhere) {
    const Real delta = single_contact_overlap();
    EXPECT_NEAR(delta, 5.106e-10, 0.002e-10);
    for (const Real x : {5e-3, 0.0, 1.5e-3}) {
        SCOPED_TRACE(fmt::format("centre at x = {} m (orifice radius 1.5e-3 m)", x));
        test::Engine eng(test::scene(one_sphere({x, 0, kR}, 5e-7)));
        eng.advance(20000);  // 10 ms: the contact's oscillation is damped out
        const ParticleStore p = eng.state().particles;
        EXPECT_LT(std::fabs(p.velocity[0].z), 1e-9);
        EXPECT_NEAR(kR - p.position[0].z, delta, 0.01 * delta);
        EXPECT_EQ((wall_force<FeatureSet<true, false>>(eng.params, p, true).second), 1);
    }
}

// Slid slowly across the rim circle while the baffle is closed (at the resting overlap, the
// tangential spring saturated at mu F_n): the bottom force does not jump by more than 1e-6
// m g between steps, and stays the one contact's. A second contact, or a history slot that
// changes at the rim, would show here as a jump of up to mu m g.
TEST(Baffle, ForceIsContinuousAcrossTheRimWhileClosed) {
    using FS = FeatureSet<true, false>;
    const Real dt = 5e-7, dx = 1e-11, r_o = 1.5e-3, mg = kMass * kG;
    for (const Real direction : {1.0, -1.0}) {
        SCOPED_TRACE(direction > 0 ? "from the orifice onto the floor" : "from the floor onto the baffle");
        const SceneDesc scene = test::scene(one_sphere({0, 0, kR}, dt));
        const SimParams prm = make_sim_params(scene);
        ParticleStore p;
        p.rotation = true;
        Pourer(scene, 0).insert(p, -1e300);
        p.position[0] = {r_o - direction * 200 * dx, 0, kR - single_contact_overlap()};
        p.velocity[0] = {direction * dx / dt, 0, 0};
        const ParticleView view = view_of(p, true);
        Vec3 previous{};
        Real worst_jump = 0;
        for (int step = 0; step < 400; ++step) {
            p.position[0].x += direction * dx;
            Vec3 f{};
            for (int s = 0; s < kWallTerms; ++s)
                f += wall_term<FS>(force_params(prm), prm.funnel, true, view, 0,
                                   WallHistoryView{p.wall_history.data(), 1}, s).force;
            if (step >= 50) {  // the spring saturates within about 10 steps
                worst_jump = std::max(worst_jump, norm(f - previous));
                EXPECT_NEAR(f.z, mg, 0.01 * mg) << "step " << step;
                EXPECT_NEAR(-direction * f.x, 0.2 * f.z, 1e-9 * mg) << "sliding: mu F_n";
            }
            previous = f;
        }
        EXPECT_LT(worst_jump, 1e-6 * mg);
    }
}

// A settled pile opened: every grain whose centre is farther than r from the orifice keeps its
// floor spring across the opening, and on the step after it has the force it would have had
// with the baffle still closed (1e-12 relative); grains over the orifice lose the baffle's.
TEST(Baffle, OpeningDisturbsNoFloorContact) {
    const SceneDesc scene = test::lattice_pile();
    test::Engine settle(scene);
    settle.advance(40000);
    const SimState before = settle.state();
    const Real r_o = settle.params.funnel.orifice_radius;

    auto twin = [&](bool open) {
        auto b = make_backend(BackendKind::Cpu, derive_features(scene), settle.params);
        b->load(before);
        b->set_baffle(true);
        if (open) b->set_baffle(false);
        return b;
    };
    auto opened = twin(true), closed = twin(false);
    SimState at_open, open_next, closed_next;
    opened->store(at_open);
    StepCounters c1, c2;
    opened->advance(1, c1);
    closed->advance(1, c2);
    opened->store(open_next);
    closed->store(closed_next);

    const ParticleStore &p0 = before.particles, &p1 = at_open.particles;
    int floor_grains = 0, baffle_grains = 0;
    for (std::size_t i = 0; i < p0.size(); ++i) {
        const Real rho = std::hypot(p0.position[i].x, p0.position[i].y);
        const Vec3 spring = p0.wall_history[i * kWallSlots + kWallBottom];
        const Vec3 spring_open = p1.wall_history[i * kWallSlots + kWallBottom];
        if (rho < r_o) {
            EXPECT_EQ(norm(spring_open), 0) << "grain " << p0.id[i] << " kept the baffle's spring";
            if (norm(spring) > 0) ++baffle_grains;
            continue;
        }
        EXPECT_EQ(norm(spring_open - spring), 0) << "grain " << p0.id[i];
        if (rho <= r_o + p0.radius[i] || p0.position[i].z >= p0.radius[i]) continue;
        ++floor_grains;
        const ParticleStore &a = open_next.particles, &b = closed_next.particles;
        ASSERT_EQ(a.id[i], b.id[i]);
        EXPECT_LE(norm(a.force[i] - b.force[i]), 1e-12 * norm(b.force[i])) << "grain " << a.id[i];
        EXPECT_EQ(norm(a.wall_history[i * kWallSlots + kWallBottom] -
                       b.wall_history[i * kWallSlots + kWallBottom]), 0) << "grain " << a.id[i];
    }
    EXPECT_GT(floor_grains, 20);
    EXPECT_GT(baffle_grains, 0);
}

// A grain in the corner between a 30 degree cone and the closed baffle rests on two contacts,
// the face and the disc, whose forces sum to its weight. A lone sphere on the level disc is
// pressed into the corner by nothing (with friction it cannot be wedged either: that needs
// mu >= cot(theta/2)), so gravity here leans 20 degrees towards the cone and the sphere is
// frictionless: then the face carries N_c = m g_x / sin(theta) and the disc N_d = m g_z - N_c
// cos(theta), both positive.
TEST(Baffle, ConeCornerGrainRestsOnTwoContacts) {
    using FS = FeatureSet<false, true>;
    const Real theta = 30 * M_PI / 180, lean = 20 * M_PI / 180, r_o = 1.5e-3;
    std::string text = one_sphere({r_o - kR * std::tan(theta / 2), 0, kR}, 5e-7, 30);
    text.replace(text.find("friction: 0.2"), 13, "friction: 0");
    const SceneDesc scene = test::scene(text);
    SimParams prm = make_sim_params(scene);
    prm.gravity = {kG * std::sin(lean), 0, -kG * std::cos(lean)};
    auto backend = make_backend(BackendKind::Cpu, derive_features(scene), prm);
    SimState state;
    Pourer(scene, 0).insert(state.particles, -1e300);
    backend->load(state);
    backend->set_baffle(true);
    StepCounters counters;
    backend->advance(40000, counters);
    backend->store(state);
    const ParticleStore& p = state.particles;
    ASSERT_LT(norm(p.velocity[0]), 1e-9) << "not at rest";
    const auto [walls, touching] = wall_force<FS>(prm, p, true);
    EXPECT_EQ(touching, 2);
    const Vec3 weight = kMass * prm.gravity;
    EXPECT_LT(norm(walls + weight), 1e-6 * norm(weight));
    const Real face = kMass * kG * std::sin(lean) / std::sin(theta);
    const Real disc = kMass * kG * std::cos(lean) - face * std::cos(theta);
    const Vec3 face_force = wall_force<FS>(prm, p, false).first;  // opened: the face alone
    EXPECT_NEAR(norm(face_force), face, 1e-6 * face);
    EXPECT_NEAR(norm(walls - face_force), disc, 1e-6 * face);
    EXPECT_GT(disc, 0.3 * kMass * kG);
}

