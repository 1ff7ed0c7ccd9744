#pragma once
#include <cmath>

#include "core/host_device.hpp"
#include "core/vec3.hpp"

namespace hopper {

/// Precomputed constants of one material pair (particle-particle or particle-wall).
/// docs/model.md §2: Y*, G*, beta; the friction coefficient mu and the tensile clamp flag.
struct PairMaterial {
    Real y_star = 0;    ///< effective Young's modulus Y* [Pa]
    Real g_star = 0;    ///< effective shear modulus G* [Pa]
    Real beta_abs = 0;  ///< |beta| = |ln e| / sqrt(ln^2 e + pi^2) [-]
    Real mu = 0;        ///< Coulomb friction coefficient [-]
    bool clamp_tensile = false;  ///< clamp F_n >= 0 (docs/model.md §3); off reproduces e exactly
    bool cap_spring_only = false;  ///< Coulomb cap on the spring only (docs/model.md §4); else on the total

    bool operator==(const PairMaterial&) const = default;
};

/// 1/Y* = (1-nu1^2)/E1 + (1-nu2^2)/E2 (docs/model.md §2). E2 = inf gives a rigid partner
/// (IEEE division by infinity gives 0).
HOPPER_HD inline Real effective_young(Real e1, Real nu1, Real e2, Real nu2) {
    const Real inv = (1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2;
    return 1 / inv;
}

/// 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2 (docs/model.md §2, corrected 2005 form).
HOPPER_HD inline Real effective_shear(Real e1, Real nu1, Real e2, Real nu2) {
    const Real inv = 2 * (2 - nu1) * (1 + nu1) / e1 + 2 * (2 - nu2) * (1 + nu2) / e2;
    return 1 / inv;
}

/// |beta| for restitution e in (0, 1]; beta = ln e / sqrt(ln^2 e + pi^2) (docs/model.md §2).
HOPPER_HD inline Real damping_beta_abs(Real restitution) {
    const Real le = log(restitution);
    return fabs(le) / sqrt(le * le + Real(M_PI) * Real(M_PI));
}

/// Builds the pair table entry from two materials (E, nu) and the pair's e and mu.
HOPPER_HD inline PairMaterial make_pair_material(Real e1, Real nu1, Real e2, Real nu2,
                                                 Real restitution, Real mu, bool clamp,
                                                 bool cap_spring_only = false) {
    PairMaterial m;
    m.y_star = effective_young(e1, nu1, e2, nu2);
    m.g_star = effective_shear(e1, nu1, e2, nu2);
    m.beta_abs = damping_beta_abs(restitution);
    m.mu = mu;
    m.clamp_tensile = clamp;
    m.cap_spring_only = cap_spring_only;
    return m;
}

}  // namespace hopper
