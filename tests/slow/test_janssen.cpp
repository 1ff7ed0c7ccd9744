// V-18 (docs/validation.md C, Janssen): in the study cylinder (D_c = 15 d, mu_w = 0.2) the base
// carries less than the weight of the grains, saturating as M_app = M_s (1 - exp(-M / M_s))
// with M_s = rho_b pi D_c^3 / (16 K mu_w), once the wall friction is mobilised. The cylinder's
// surface slides up at 1 mm/s (seen from the wall, a base lowered at that speed), which
// mobilises it fully; the loads are those the walls exert on the settled grains.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "model/features.hpp"
#include "physics/particle_forces.hpp"
#include "sim/replica_run.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

constexpr int kBins = 12;  // height bins of the near-wall stress ratio

/// The vertical loads of the walls on the grains and the pressure profile on the cylinder.
struct WallLoads {
    Real base = 0;    ///< upward force of the bottom and the closed baffle [N]
    Real wall = 0;    ///< upward friction force of the cylinder [N]
    Real weight = 0;  ///< of the grains in the funnel [N]
    /// per height bin: the cylinder's normal force, its upward friction, the grains' weight
    std::vector<Real> normal = std::vector<Real>(kBins), friction = normal, bin_weight = normal;
};

/// The wall terms of particle_forces on each grain, on a copy of the histories (evaluating a
/// contact advances its spring). Bins of height h / kBins up to the top centre h.
WallLoads wall_loads(const SimParams& prm, ParticleStore p, Real height) {
    using FS = FeatureSet<true, false>;
    const ParticleView view = view_of(p, true);
    const ForceParams fp = force_params(prm);
    WallLoads l;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.active[i]) continue;
        const WallHistoryView hist{&p.wall_history[i * kWallSlots], 1};
        auto term = [&](int s) { return wall_term<FS>(fp, prm.funnel, true, view, i, hist, s).force; };
        const Vec3 cyl = term(kTermCylinder);
        const int bin = std::clamp(int(p.position[i].z / height * kBins), 0, kBins - 1);
        const Real w = p.mass[i] * -prm.gravity.z;
        l.base += term(kTermBottom).z + term(kTermBaffle).z;
        l.wall += cyl.z;
        l.weight += w;
        l.normal[bin] += std::hypot(cyl.x, cyl.y);
        l.friction[bin] += cyl.z;
        l.bin_weight[bin] += w;
    }
    return l;
}

struct Fill {
    int grains;
    Real weight, base, wall, top;  // loads averaged over the hold [N]; top centre height [m]
    Real stress_ratio;             // sigma_rr / sigma_zz next to the wall, mid-height
};

/// Pours and settles `grains`, then holds the pile for 20 ms with the wall sliding, averaging
/// the loads over 20 samples.
Fill fill_and_weigh(int grains, Real wall_speed) {
    const SceneDesc s = test::scene(test::study_particles_yaml(0.8) + fmt::format(R"(  count: {}
funnel:
  diameter: 15 d
  orifice_diameter: 3 d
  cylinder_wall_speed: {}
young_modulus_scale: 0.01
neighbor_skin: 0.1 d
stages: [pour, settle]
pour:
  height: 45 d
  speed: 0.5
  seed: 3
settle:
  max_time: 0.5
)", grains, wall_speed));
    const SimParams prm = make_sim_params(s);
    ReplicaRun settle(s, make_cpu_backend(derive_features(s), prm));
    settle.run();
    SimState pile;
    settle.backend().store(pile);
    Real top = 0;
    for (const Vec3& x : pile.particles.position) top = std::max(top, x.z);

    Backend& b = settle.backend();
    StepCounters c;
    const int samples = 20;
    const int64_t every = std::llround(1e-3 / prm.dt);
    Fill f{grains, 0, 0, 0, top, 0};
    WallLoads sum;
    for (int k = 0; k < samples; ++k) {
        b.advance(every, c);
        SimState st;
        b.store(st);
        const WallLoads l = wall_loads(prm, st.particles, top);
        f.weight += l.weight / samples;
        f.base += l.base / samples;
        f.wall += l.wall / samples;
        for (int j = 0; j < kBins; ++j) {
            sum.normal[j] += l.normal[j];
            sum.friction[j] += l.friction[j];
            sum.bin_weight[j] += l.bin_weight[j];
        }
    }
    // Janssen's slice balance: sigma_zz at a height carries the weight above it less the wall
    // friction above it; the wall pressure is the normal force over the bin's wall area
    const Real rc = s.funnel_diameter / 2, area = M_PI * rc * rc, dz = top / kBins;
    Real above_w = 0, above_f = 0, ratio = 0;
    int used = 0;
    for (int j = kBins - 1; j >= 0; --j) {
        above_w += sum.bin_weight[j];
        above_f += sum.friction[j];
        const Real sigma_zz = (above_w - above_f) / area;
        const Real sigma_rr = sum.normal[j] / (2 * M_PI * rc * dz);
        if (j >= kBins / 4 && j < 3 * kBins / 4) {  // away from the base and the free surface
            ratio += sigma_rr / sigma_zz;
            ++used;
        }
    }
    f.stress_ratio = ratio / used;
    return f;
}

}  // namespace

TEST(Janssen, TheBaseLoadSaturatesWithTheFillAsJanssenSays) {
    const Real mu_w = 0.2, rho = 2500, d = 1e-3, dc = 15 * d, g = 9.81;
    std::vector<Fill> fills;
    for (int n : {1250, 2500, 3750, 5000}) {
        fills.push_back(fill_and_weigh(n, 1e-3));
        const Fill& f = fills.back();
        std::printf("%5d grains, top %.1f d: base %.4f N of %.4f N (%.1f %%), wall friction %.4f N, "
                    "balance %.2e, sigma_rr/sigma_zz %.3f\n",
                    f.grains, f.top / d, f.base, f.weight, 100 * f.base / f.weight, f.wall,
                    (f.base + f.wall) / f.weight - 1, f.stress_ratio);
    }
    // one-parameter fit of M_app = M_s (1 - exp(-M / M_s)) by least squares over M_s (golden
    // section on a bracket that holds the minimum)
    auto residual = [&](Real ms) {
        Real r = 0;
        for (const Fill& f : fills) {
            const Real m = f.weight / g, app = f.base / g;
            r += std::pow(app - ms * (1 - std::exp(-m / ms)), 2);
        }
        return r;
    };
    Real lo = 1e-4, hi = 1.0;
    for (int it = 0; it < 200; ++it) {
        const Real a = hi - (hi - lo) * 0.618, b = lo + (hi - lo) * 0.618;
        if (residual(a) < residual(b)) hi = b;
        else lo = a;
    }
    const Real ms = (lo + hi) / 2;
    Real mean = 0, total = 0;
    for (const Fill& f : fills) mean += f.base / g / fills.size();
    for (const Fill& f : fills) total += std::pow(f.base / g - mean, 2);
    const Real r2 = 1 - residual(ms) / total;
    // bulk density from the tallest fill's height: rho_b = M / (A h), h = top centre + d/2
    const Fill& last = fills.back();
    const Real rho_b = last.weight / g / (M_PI * dc * dc / 4 * (last.top + d / 2));
    const Real k_fit = rho_b * M_PI * dc * dc * dc / (16 * mu_w * ms);
    Real k_wall = 0;
    for (const Fill& f : fills) k_wall += f.stress_ratio / fills.size();
    std::printf("Janssen fit: M_s = %.3f g (%.0f grains), R^2 = %.4f, rho_b = %.0f kg/m^3 "
                "(phi %.3f), K from M_s %.3f, K at the wall %.3f\n",
                1e3 * ms, ms / (rho * M_PI / 6 * d * d * d), r2, rho_b, rho_b / rho, k_fit, k_wall);
    for (const Fill& f : fills) {
        EXPECT_NEAR((f.base + f.wall) / f.weight, 1, 0.01) << f.grains << " grains: the loads do not balance the weight";
    }
    EXPECT_GT(last.base / last.weight, 0.5) << "docs/validation.md: 50-75 % at the study fill";
    EXPECT_LT(last.base / last.weight, 0.8);
    EXPECT_GT(r2, 0.99) << "the base load does not saturate like Janssen's law";
    EXPECT_GT(k_fit, 0.4);
    EXPECT_LT(k_fit, 0.9);
    EXPECT_NEAR(k_fit / k_wall, 1, 0.1) << "K from the saturation mass and from the wall stresses differ";
}
