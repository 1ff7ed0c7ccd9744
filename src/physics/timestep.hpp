#pragma once
#include <cmath>

#include "core/host_device.hpp"
#include "core/vec3.hpp"

namespace hopper {

/// Rayleigh time t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2(1+nu))
/// (docs/model.md §6; LIGGGHTS fix check/timestep/gran, EDEM).
HOPPER_HD inline Real rayleigh_time(Real radius, Real density, Real young, Real poisson) {
    const Real shear = young / (2 * (1 + poisson));
    return Real(M_PI) * radius * sqrt(density / shear) / (Real(0.1631) * poisson + Real(0.8766));
}

/// Elastic Hertz maximum overlap at normal impact speed v:
/// delta_max = (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5) (docs/model.md §6).
HOPPER_HD inline Real hertz_max_overlap(Real m_star, Real r_star, Real y_star, Real v) {
    return pow(15 * m_star * v * v / (16 * y_star * sqrt(r_star)), Real(0.4));
}

/// Elastic Hertz contact duration t_c = 2.9432 delta_max / v (docs/model.md §6).
HOPPER_HD inline Real hertz_contact_time(Real m_star, Real r_star, Real y_star, Real v) {
    return Real(2.9432) * hertz_max_overlap(m_star, r_star, y_star, v) / v;
}

/// Largest velocity-Verlet step that stays stable through an impact at speed v: the Hertz
/// tangent stiffness peaks at S_n = 2 Y* sqrt(R* delta_max); the scheme needs omega dt < 2
/// with omega = sqrt(S_n/m*) (the tangential mode, k_t/(2 m*/7) for a sphere, is checked too).
HOPPER_HD inline Real verlet_stability_limit(Real m_star, Real r_star, Real y_star, Real g_star,
                                             Real v) {
    const Real a = sqrt(r_star * hertz_max_overlap(m_star, r_star, y_star, v));
    const Real omega_n = sqrt(2 * y_star * a / m_star);
    const Real omega_t = sqrt(8 * g_star * a / (Real(2) / 7 * m_star));
    return 2 / (omega_n > omega_t ? omega_n : omega_t);
}

}  // namespace hopper
