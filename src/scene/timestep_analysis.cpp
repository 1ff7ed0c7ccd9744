#include "scene/timestep_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "physics/material.hpp"
#include "physics/timestep.hpp"

namespace hopper {

bool TimestepAnalysis::unstable() const {
    return time_step > stability_limit || steps_per_collision < kMinStepsPerCollision;
}
bool TimestepAnalysis::coarse() const { return steps_per_collision < kCoarseSteps; }

Real expected_impact_speed(const SceneDesc& s) {
    Real start_speed = s.pour_speed + std::sqrt(3.0) * s.pour_speed_spread;
    Real top = s.pour_height;
    if (s.pour_mode == PourMode::Given) {
        start_speed = 0;
        top = 0;
        for (const auto& p : s.given) {
            start_speed = std::max(start_speed, norm(p.velocity));
            top = std::max(top, p.position.z);
        }
    }
    const Real fall = std::max<Real>(top, 0);
    return std::sqrt(start_speed * start_speed + 2 * s.gravity * fall) + 1e-6;
}

Real auto_neighbor_skin(const SceneDesc& s) {
    const Real skin = 2 * kAutoSkinSteps * expected_impact_speed(s) * s.time_step;
    return std::clamp(skin, Real(0.1) * s.diameter, Real(0.5) * s.diameter);
}

TimestepAnalysis analyse_timestep(const SceneDesc& s) {
    TimestepAnalysis a;
    const MaterialDesc& p = s.particle;
    const MaterialDesc& w = s.wall;
    const Real r = s.radius(), m = s.particle_mass();
    a.time_step = s.time_step;
    a.impact_speed = expected_impact_speed(s);
    a.rayleigh_time = rayleigh_time(r, s.density, p.young_modulus, p.poisson_ratio);
    const Real y_pp = effective_young(p.young_modulus, p.poisson_ratio, p.young_modulus, p.poisson_ratio);
    const Real g_pp = effective_shear(p.young_modulus, p.poisson_ratio, p.young_modulus, p.poisson_ratio);
    const Real y_pw = effective_young(p.young_modulus, p.poisson_ratio, w.young_modulus, w.poisson_ratio);
    const Real g_pw = effective_shear(p.young_modulus, p.poisson_ratio, w.young_modulus, w.poisson_ratio);
    const Real v = a.impact_speed;
    // pp: m* = m/2, R* = R/2; pw: m* = m, R* = R (walls are spheres of infinite R and mass)
    a.contact_time_pp = hertz_contact_time(m / 2, r / 2, y_pp, v);
    a.contact_time_pw = hertz_contact_time(m, r, y_pw, v);
    a.max_overlap_pp = hertz_max_overlap(m / 2, r / 2, y_pp, v);
    a.max_overlap_pw = hertz_max_overlap(m, r, y_pw, v);
    a.stability_limit = std::min(verlet_stability_limit(m / 2, r / 2, y_pp, g_pp, v),
                                 verlet_stability_limit(m, r, y_pw, g_pw, v));
    a.steps_per_collision = std::min(a.contact_time_pp, a.contact_time_pw) / s.time_step;
    return a;
}

std::string describe_timestep(const SceneDesc& s, const TimestepAnalysis& a) {
    return fmt::format(
        "time step {:.3e} s\n"
        "  Rayleigh time t_R          {:.4e} s   (dt = {:.1f} % of t_R)\n"
        "  expected impact speed      {:.3f} m/s\n"
        "  Hertz contact time pp / pw {:.3e} / {:.3e} s\n"
        "  max overlap pp / pw        {:.3e} / {:.3e} m  ({:.2e} d)\n"
        "  steps per collision        {:.1f}{}\n"
        "  Verlet stability limit     {:.3e} s  (dt / limit = {:.2f})\n",
        s.time_step, a.rayleigh_time, 100 * s.time_step / a.rayleigh_time, a.impact_speed,
        a.contact_time_pp, a.contact_time_pw, a.max_overlap_pp, a.max_overlap_pw,
        std::max(a.max_overlap_pp, a.max_overlap_pw) / s.diameter, a.steps_per_collision,
        a.unstable() ? "  (UNRESOLVED: refused)" : a.coarse() ? "  (coarse)" : "",
        a.stability_limit, s.time_step / a.stability_limit);
}

}  // namespace hopper
