// The contact physics on SimdReal (core/simd_real.hpp: one pair per lane, as the CPU's pair
// lanes run it, cpu/pair_lanes.cpp) against the same physics on a double, lane by lane: every
// lane must have the scalar code's bits, force, torque factors and history, whichever branch
// of the Coulomb caps, the history rotation or the tensile clamp its neighbours take.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "physics/material.hpp"
#include "physics/particle_forces.hpp"

using namespace hopper;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

/// One touching pair of study spheres (d = 1 mm, E = 70 GPa), its tangential history and
/// which of its bodies is glued.
struct Case {
    PairBodies<Real> bodies;
    Vec3 history;
};

Case make_case(std::mt19937_64& rng, int kind) {
    std::uniform_real_distribution<Real> u(-1, 1);
    const Real r = 5e-4, m = 1.3e-6;
    Case c;
    PairBodies<Real>& b = c.bodies;
    b.ra = r * (1 + 0.03 * u(rng));
    b.rb = r * (1 + 0.03 * u(rng));
    b.ma = m * (1 + 0.05 * u(rng));
    b.mb = m * (1 + 0.05 * u(rng));
    const Real overlap = 1e-7 * (1.5 + u(rng));
    const Vec3 raw{u(rng), u(rng), 1.5 + u(rng)};
    const Vec3 dir = (1 / norm(raw)) * raw;  // from b to a
    b.d = (b.ra + b.rb - overlap) * dir;
    b.dist2 = norm2(b.d);
    b.fixed_a = kind == 5;
    b.fixed_b = kind == 6;
    b.vr = {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)};
    b.wa = {20 * u(rng), 20 * u(rng), 20 * u(rng)};
    b.wb = {20 * u(rng), 20 * u(rng), 20 * u(rng)};
    c.history = {1e-8 * u(rng), 1e-8 * u(rng), 1e-8 * u(rng)};
    if (kind == 1) c.history = {};                       // a new contact: no history to rotate
    if (kind == 2) c.history = 3e-9 * dir;               // parallel to n: nothing survives
    if (kind == 3) c.history = {1e-5, -2e-5, 1e-5};      // far past the cone: slides
    if (kind == 4) b.vr = b.vr + 5.0 * dir;              // pulling apart fast: F_n < 0, no cap
    return c;
}

/// Every kind of case, shuffled into lanes, for one material.
void expect_lanes_equal_scalar(const PairMaterial& mat) {
    ForceParams fp{};
    fp.particle_particle = mat;
    fp.dt = 5e-7;
    std::mt19937_64 rng(3);
    std::vector<Case> cases;
    for (int n = 0; n < 64; ++n) cases.push_back(make_case(rng, n % 7));
    std::shuffle(cases.begin(), cases.end(), rng);
    for (std::size_t g = 0; g + kLanes <= cases.size(); g += kLanes) {
        const auto lane = [&](int l) -> const Case& { return cases[g + l]; };
        const auto lanes3 = [&](auto pick) {
            return Vec3T<SimdReal>{SimdReal::from([&](int l) { return pick(lane(l)).x; }),
                                   SimdReal::from([&](int l) { return pick(lane(l)).y; }),
                                   SimdReal::from([&](int l) { return pick(lane(l)).z; })};
        };
        const auto lanes1 = [&](auto pick) { return SimdReal::from([&](int l) { return pick(lane(l)); }); };
        PairBodies<SimdReal, SimdMask> p;
        p.d = lanes3([](const Case& c) { return c.bodies.d; });
        p.dist2 = lanes1([](const Case& c) { return c.bodies.dist2; });
        p.ra = lanes1([](const Case& c) { return c.bodies.ra; });
        p.rb = lanes1([](const Case& c) { return c.bodies.rb; });
        p.ma = lanes1([](const Case& c) { return c.bodies.ma; });
        p.mb = lanes1([](const Case& c) { return c.bodies.mb; });
        p.fixed_a = lanes1([](const Case& c) { return c.bodies.fixed_a ? 1.0 : 0.0; }) == SimdReal(1.0);
        p.fixed_b = lanes1([](const Case& c) { return c.bodies.fixed_b ? 1.0 : 0.0; }) == SimdReal(1.0);
        p.vr = lanes3([](const Case& c) { return c.bodies.vr; });
        p.wa = lanes3([](const Case& c) { return c.bodies.wa; });
        p.wb = lanes3([](const Case& c) { return c.bodies.wb; });
        Vec3T<SimdReal> h = lanes3([](const Case& c) { return c.history; });
        const PairForce<SimdReal> f = touching_pair<true, SimdReal, SimdReal, SimdMask, SimdReal>(fp, p, &h);
        for (int l = 0; l < kLanes; ++l) {
            Vec3 hs = lane(l).history;
            const PairForce<Real> s = touching_pair<true, Real, Real, bool, Real>(fp, lane(l).bodies, &hs);
            const auto at = [l](const Vec3T<SimdReal>& v) { return Vec3{v.x[l], v.y[l], v.z[l]}; };
            EXPECT_TRUE(same_bits(at(f.force_on_a), s.force_on_a)) << "group " << g << " lane " << l;
            EXPECT_TRUE(same_bits(at(f.n_cross_ft), s.n_cross_ft)) << "group " << g << " lane " << l;
            EXPECT_TRUE(same_bits(f.arm_a[l], s.arm_a) && same_bits(f.arm_b[l], s.arm_b)) << "group " << g;
            EXPECT_TRUE(same_bits(at(h), hs)) << "history, group " << g << " lane " << l;
        }
    }
}

TEST(SimdReal, LanesGiveTheScalarBitsWithTheTotalCap) {
    expect_lanes_equal_scalar(make_pair_material(70e9, 0.25, 70e9, 0.25, 0.8, 0.2, false));
}

TEST(SimdReal, LanesGiveTheScalarBitsWithTheSpringCapAndTheTensileClamp) {
    expect_lanes_equal_scalar(make_pair_material(70e9, 0.25, 70e9, 0.25, 0.8, 0.2, true, true));
}

// The cases above reach the branches the lanes must mix: a lane pulled apart (F_n < 0, no
// clamp: the cap is 0 and F_t vanishes) and a lane sliding on the Coulomb cone (|F_t| = mu F_n).
TEST(SimdReal, TheCasesReachTheCapsBranches) {
    const PairMaterial mat = make_pair_material(70e9, 0.25, 70e9, 0.25, 0.8, 0.2, false);
    ForceParams fp{};
    fp.particle_particle = mat;
    fp.dt = 5e-7;
    std::mt19937_64 rng(3);
    for (int n = 0; n < 64; ++n) {
        Case c = make_case(rng, n % 7);
        const PairForce<Real> f = touching_pair<true, Real, Real, bool, Real>(fp, c.bodies, &c.history);
        const Vec3 normal = (1 / std::sqrt(c.bodies.dist2)) * c.bodies.d;
        const Real f_n = dot(f.force_on_a, normal), f_t = norm(f.n_cross_ft);
        if (n % 7 == 4) {
            EXPECT_LT(f_n, 0) << n;
            EXPECT_EQ(f_t, 0) << n;
        }
        if (n % 7 == 3) {
            EXPECT_NEAR(f_t, mat.mu * f_n, 1e-9 * f_n) << n;
        }
    }
}

}  // namespace
