#include "model/precision_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/material.hpp"
#include "physics/timestep.hpp"

namespace hopper {

namespace {

template <class T>
Real spacing_at(Real x) {
    const T v = static_cast<T>(x);
    return static_cast<Real>(std::nextafter(v, std::numeric_limits<T>::infinity()) - v);
}

}  // namespace

PrecisionAnalysis analyse_precision(const SceneDesc& s) {
    PrecisionAnalysis a;
    a.mode = s.precision;
    // the funnel frame: the axis is z, the orifice plane z = 0; particles start at most at the
    // pour height (or the highest given one) and are removed below -removal_depth
    Real top = s.pour_height + s.diameter;
    for (const GivenParticle& g : s.given) top = std::max(top, std::abs(g.position.z) + s.diameter);
    a.extent = std::max({s.funnel_diameter / 2, top, s.removal_depth});
    a.position_resolution = s.precision == Precision::Float ? spacing_at<float>(a.extent)
                                                            : spacing_at<double>(a.extent);
    const MaterialDesc& p = s.particle;
    const Real y_pp = effective_young(p.young_modulus, p.poisson_ratio, p.young_modulus, p.poisson_ratio);
    const Real r_star = s.radius() / 2, m_star = s.particle_mass() / 2;
    // F = (4/3) Y* sqrt(R*) dn^(3/2) (docs/model.md §3) carrying F = m g
    // a scene without gravity (impact tests) is judged as if it had earth's: its resting
    // contacts are then the ones a real pile would have
    const Real weight = s.particle_mass() * (s.gravity > 0 ? s.gravity : 9.81);
    a.static_overlap = std::pow(3 * weight / (4 * y_pp * std::sqrt(r_star)), 2.0 / 3.0);
    a.slow_impact_overlap = hertz_max_overlap(m_star, r_star, y_pp, PrecisionAnalysis::kSlowImpact);
    return a;
}

std::string describe_precision(const PrecisionAnalysis& a) {
    return fmt::format(
        "precision {}: positions up to {:.3g} m resolved to {:.2e} m; overlaps of a resting "
        "contact (one weight) {:.2e} m = {:.3g} units, of a {:g} m/s impact {:.2e} m = {:.3g} "
        "units{}\n",
        precision_name(a.mode), a.extent, a.position_resolution, a.static_overlap, a.static_units(),
        PrecisionAnalysis::kSlowImpact, a.slow_impact_overlap, a.impact_units(),
        a.resolved() ? "" : "  (UNRESOLVED)");
}

std::string precision_warning(const SceneDesc& s) {
    const PrecisionAnalysis a = analyse_precision(s);
    if (a.resolved()) return {};
    return fmt::format(
        "warning: {}: precision {} holds positions at this scene's size ({:.3g} m) only to "
        "{:.2e} m; a resting contact overlaps {:.2e} m ({:.2g} of that) and a {:g} m/s impact "
        "{:.2e} m ({:.3g} of that), while a contact's force needs {:g} of them to be known within "
        "1.5 %: those forces are noise. Use precision mixed or double\n",
        s.path, precision_name(a.mode), a.extent, a.position_resolution, a.static_overlap,
        a.static_units(), PrecisionAnalysis::kSlowImpact, a.slow_impact_overlap, a.impact_units(),
        PrecisionAnalysis::kResolvedUnits);
}

}  // namespace hopper
