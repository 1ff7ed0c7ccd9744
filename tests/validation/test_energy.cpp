// Energy balance of a closed funnel (docs/validation.md V-15): with e = 1 and mu = 0 the total
// energy (kinetic + potential + elastic contact energy) is conserved within the integrator's
// error; with damping and friction it never grows.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>

#include "physics/integration.hpp"
#include "physics/walls.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

/// Elastic energy of a Hertz contact, (8/15) Y* sqrt(R*) delta^(5/2) (docs/validation.md V-15).
Real hertz_energy(Real y_star, Real r_star, Real dn) {
    return dn > 0 ? 8.0 / 15.0 * y_star * std::sqrt(r_star) * std::pow(dn, 2.5) : 0;
}

struct Energy {
    Real kinetic = 0, total = 0;
};

Energy total_energy(const test::Engine& e, bool baffle) {
    const SimState st = e.state();
    const ParticleStore& p = st.particles;
    const SimParams& prm = e.params;
    Energy out;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.active[i]) continue;
        Real ke = 0.5 * p.mass[i] * norm2(p.velocity[i]);
        if (p.rotation) ke += 0.5 * sphere_inertia(p.mass[i], p.radius[i]) * norm2(p.omega[i]);
        out.kinetic += ke;
        out.total += ke - p.mass[i] * dot(prm.gravity, p.position[i]);
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const Real dn = p.radius[i] + p.radius[j] - norm(p.position[i] - p.position[j]);
            out.total += hertz_energy(prm.particle_particle.y_star,
                                      p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]), dn);
        }
        const FunnelGeometry& g = prm.funnel;
        const Real r = p.radius[i];
        for (const WallContact& c : {cylinder_contact(g, p.position[i], r),
                                     bottom_contact<false>(g, p.position[i], r, baffle),
                                     baffle_contact<false>(g, p.position[i], r, baffle)})
            if (c.touching) out.total += hertz_energy(prm.particle_wall.y_star, r, r - c.distance);
    }
    return out;
}

/// ~250 study spheres on a loose lattice in the closed funnel, random velocities ~0.3 m/s.
std::string box_scene(Real restitution, Real friction, Real dt) {
    return fmt::format(R"(particles:
  count: 250
  diameter: 1.0e-3
  density: 2500
  young_modulus: 70.0e9
  poisson_ratio: 0.25
  friction: {1}
  restitution: {0}
funnel:
  diameter: 10 d
  orifice_diameter: 3 d
time_step: {2}
stages: [pour]
pour:
  mode: lattice
  height: 12 d
  speed: 0
  speed_spread: 0.5
  seed: 3
)",
                       restitution, friction, dt);
}

}  // namespace

TEST(Energy, ElasticFrictionlessBoxConservesEnergy) {
    // 1e5 steps at dt = 1e-7 (0.2 t_R): docs/validation.md V-15 expects |dE/E| < 1e-3; we hold the
    // drift to 1e-4 of the initial kinetic energy, the energy that moves through contacts
    // (measured: 1e-5).
    test::Engine e(test::scene(box_scene(1.0, 0.0, 1e-7)));
    const Energy e0 = total_energy(e, true);
    Real worst = 0;
    for (int k = 0; k < 20; ++k) {
        e.advance(5000);
        const Energy ek = total_energy(e, true);
        worst = std::max(worst, std::fabs(ek.total - e0.total));
    }
    EXPECT_EQ(e.counters.step, 100000);
    EXPECT_LT(worst, 1e-4 * e0.kinetic) << "initial kinetic energy " << e0.kinetic;
    RecordProperty("relative_drift", fmt::format("{:.3e}", worst / e0.kinetic));
    // mu = 0: no torque, the spheres never spin (and the frictionless build has no omega)
    const SimState st = e.state();
    EXPECT_FALSE(st.particles.rotation);
    EXPECT_TRUE(st.particles.omega.empty());
    EXPECT_TRUE(st.particles.wall_history.empty());
    EXPECT_TRUE(st.rows.history.empty());  // no tangential history storage at all
    EXPECT_GT(st.rows.partner.size(), 0u);
}

TEST(Energy, HalvingTheStepReducesTheDrift) {
    // velocity Verlet is second order: halving dt must cut the energy error by >~ 4x (V-15)
    Real drift[2];
    int idx = 0;
    for (const Real dt : {4e-7, 2e-7}) {
        test::Engine e(test::scene(box_scene(1.0, 0.0, dt)));
        const Energy e0 = total_energy(e, true);
        Real worst = 0;
        const int64_t steps = static_cast<int64_t>(std::llround(4e-3 / dt));
        for (int k = 0; k < 20; ++k) {
            e.advance(steps / 20);
            worst = std::max(worst, std::fabs(total_energy(e, true).total - e0.total));
        }
        drift[idx++] = worst;
    }
    EXPECT_GT(drift[0] / drift[1], 3.0) << drift[0] << " vs " << drift[1];
    RecordProperty("drift_ratio", fmt::format("{:.2f}", drift[0] / drift[1]));
}

TEST(Energy, DampedFrictionalBoxNeverGainsEnergy) {
    test::Engine e(test::scene(box_scene(0.8, 0.2, 5e-7)));
    Energy prev = total_energy(e, true);
    const Real e0 = prev.total, ke0 = prev.kinetic;
    for (int k = 0; k < 200; ++k) {
        e.advance(500);
        const Energy now = total_energy(e, true);
        // allowed: round-off and the elastic-energy sampling error of one step
        ASSERT_LE(now.total, prev.total + 1e-4 * ke0) << "sample " << k;
        prev = now;
    }
    EXPECT_LT(prev.total, e0 - 0.5 * ke0);  // most of the motion has been dissipated
}
