// Tangential history transport (docs/model.md §4; docs/validation.md V-11).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "physics/hertz_mindlin.hpp"
#include "physics/tangential_history.hpp"

using namespace hopper;

TEST(TangentialHistory, ProjectAndRescaleKeepsLengthAndLiesInPlane) {
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<Real> u(-1, 1);
    for (int trial = 0; trial < 1000; ++trial) {
        Vec3 n{u(gen), u(gen), u(gen)};
        n = (1 / norm(n)) * n;
        const Vec3 xi{u(gen), u(gen), u(gen)};
        const Vec3 out = rotate_history_into_plane(xi, n);
        EXPECT_NEAR(dot(out, n), 0, 1e-14);
        EXPECT_NEAR(norm(out), norm(xi), 1e-14 * norm(xi));
    }
    EXPECT_EQ(norm(rotate_history_into_plane({0, 0, 2}, {0, 0, 1})), 0);  // no tangential part
}

// V-11: a preloaded pair with a pre-stressed spring turns as a rigid body by 90 degrees in N
// steps (both spheres spinning at the pair rate). v_t is zero exactly, the spring keeps its
// length to round-off and turns with the pair.
TEST(TangentialHistory, RigidRotationOfAPairTurnsTheSpringWithIt) {
    const PairMaterial m = make_pair_material(70e9, 0.25, 70e9, 0.25, 0.8, 0.2, false);
    const Real radius = 5e-4, mass = 1.309e-6, dn = 1e-7, dist = 2 * radius - dn;
    const Real c = radius - dn / 2;
    const Real fn = hertz_stiffness(m, radius / 2, dn).k_n * dn;
    const Real kt = hertz_stiffness(m, radius / 2, dn).k_t;
    for (const int steps : {100, 1000}) {
        const Real total = M_PI / 2, dtheta = total / steps, dt = 1e-6;
        const Real rate = dtheta / dt;  // rotation about y; n turns in the x-z plane
        Vec3 xi{0, 0, -0.5 * m.mu * fn / kt};  // along the direction the contact point moves
        const Vec3 axis{0, rate, 0};
        const Real xi0 = norm(xi);
        for (int s = 1; s <= steps; ++s) {
            const Real th = s * dtheta;
            const Vec3 n{std::cos(th), 0, -std::sin(th)};
            const Vec3 vr = cross(axis, dist * n);  // relative velocity of a rigid rotation
            const Vec3 arm_omega = c * axis + c * axis;
            const ContactForce f = hertz_mindlin<true>(m, radius / 2, mass / 2, n, dn, vr, arm_omega, &xi, dt);
            ASSERT_LT(norm(f.tangential), m.mu * f.normal);
        }
        EXPECT_NEAR(norm(xi), xi0, 1e-10 * xi0) << steps << " steps";
        // after 90 degrees, n = (0,0,-1) and the spring that pointed along -z now points along -x
        EXPECT_NEAR(xi.x / xi0, -1, 1e-10);
        EXPECT_NEAR(xi.z / xi0, 0, 1e-10);
    }
}

TEST(TangentialHistory, CapStoresOnlyTheElasticPart) {
    Vec3 ft{3, 4, 0};  // |F_t| = 5 above a cap of 1
    Vec3 xi{};
    const Vec3 vt{0.1, 0, 0};
    coulomb_cap(ft, xi, 1.0, 100.0, 2.0, vt);
    EXPECT_NEAR(norm(ft), 1.0, 1e-15);
    // spring force -k_t xi plus dashpot -gamma v_t reproduces the capped force
    const Vec3 rebuilt = -100.0 * xi - 2.0 * vt;
    EXPECT_NEAR(rebuilt.x, ft.x, 1e-14);
    EXPECT_NEAR(rebuilt.y, ft.y, 1e-14);
}

// docs/model.md §4, spring cap: the spring alone is checked against the cap
TEST(TangentialHistory, SpringCapLetsAStickingDashpotExceedTheCapAndSlidesWithoutIt) {
    const double kt = 100, gamma = 2, cap = 1;
    const Vec3 vt{0.5, 0, 0};
    // sticking: the spring (0.5) is under the cap, the dashpot (1.0) takes the total above it
    Vec3 xi{0.005, 0, 0};
    Vec3 ft = -kt * xi - gamma * vt;
    const Vec3 before = ft;
    coulomb_cap_spring(ft, xi, cap, kt);
    EXPECT_EQ(ft.x, before.x) << "a sticking contact keeps its dashpot, over the cap or not";
    EXPECT_GT(norm(ft), cap);
    // sliding: the spring (3, 4) = 5 is over the cap: scaled onto it, no dashpot
    xi = {-0.03, -0.04, 0};
    ft = -kt * xi - gamma * vt;
    coulomb_cap_spring(ft, xi, cap, kt);
    EXPECT_NEAR(norm(ft), cap, 1e-15);
    EXPECT_NEAR(ft.x, 0.6, 1e-15);
    EXPECT_NEAR(ft.y, 0.8, 1e-15);
    const Vec3 spring = -kt * xi;
    EXPECT_NEAR(spring.x, ft.x, 1e-14) << "the stored spring is the sliding force";
    EXPECT_NEAR(spring.y, ft.y, 1e-14);
}
