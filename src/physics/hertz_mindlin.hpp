#pragma once
#include <cmath>

#include "core/host_device.hpp"
#include "core/vec3.hpp"
#include "physics/material.hpp"
#include "physics/tangential_history.hpp"

namespace hopper {

/// Hertz normal stiffnesses at overlap dn (physics.md section 3):
/// S_n = 2 Y* sqrt(R* dn) (tangent), k_n = (4/3) Y* sqrt(R* dn) (secant), S_t = 8 G* sqrt(R* dn).
struct HertzStiffness {
    Real s_n, k_n, k_t;
};
HOPPER_HD inline HertzStiffness hertz_stiffness(const PairMaterial& m, Real r_star, Real dn) {
    const Real a = sqrt(r_star * dn);  // contact radius
    return {2 * m.y_star * a, Real(4) / 3 * m.y_star * a, 8 * m.g_star * a};
}

/// Damping coefficient gamma = 2 sqrt(5/6) |beta| sqrt(S m*) (physics.md 3 and 4; with this
/// prefactor the restitution is exactly e when tensile force is allowed, physics.md 3.1).
HOPPER_HD inline Real hertz_damping(const PairMaterial& m, Real stiffness, Real m_star) {
    const Real two_sqrt_five_sixths = Real(1.8257418583505538);  // 2 sqrt(5/6)
    return two_sqrt_five_sixths * m.beta_abs * sqrt(stiffness * m_star);
}

/// Force of one contact on body a (the partner b feels the opposite force).
struct ContactForce {
    Real normal = 0;     ///< F_n, signed: > 0 repulsive [N]
    Vec3 tangential{};   ///< F_t on a [N]
};

/// Hertz-Mindlin contact with tangential history (physics.md 3, 4 and the recommended
/// implementation in 4.1). Conventions (physics.md 1): n points from b to a, dn > 0 is the
/// overlap, vr = v_a - v_b, arm_omega = c_a w_a + c_b w_b with lever arms c = R - dn/2.
/// The force on a is F_n n + F_t. With kFriction false the tangential part and the history
/// are absent (xi is not touched and may be null).
template <bool kFriction>
HOPPER_HD inline ContactForce hertz_mindlin(const PairMaterial& m, Real r_star, Real m_star,
                                            Vec3 n, Real dn, Vec3 vr, Vec3 arm_omega, Vec3* xi,
                                            Real dt) {
    const HertzStiffness k = hertz_stiffness(m, r_star, dn);
    const Real vn = dot(vr, n);
    ContactForce out;
    out.normal = k.k_n * dn - hertz_damping(m, k.s_n, m_star) * vn;
    if (m.clamp_tensile && out.normal < 0) out.normal = 0;
    if constexpr (kFriction) {
        const Vec3 vt = vr - vn * n - cross(arm_omega, n);
        Vec3 h = rotate_history_into_plane(*xi, n);
        h += dt * vt;
        const Real gamma_t = hertz_damping(m, k.k_t, m_star);
        Vec3 ft = (-k.k_t) * h - gamma_t * vt;
        const Real cap = m.mu * (out.normal > 0 ? out.normal : Real(0));
        coulomb_cap(ft, h, cap, k.k_t, gamma_t, vt);
        *xi = h;
        out.tangential = ft;
    }
    return out;
}

/// Torque on a body with lever arm c from the tangential force F_t acting on it at its contact
/// point -c n (physics.md 1: tau_a = -c_a n x F_t; for b, use c_b and the same F_t of a).
HOPPER_HD inline Vec3 contact_torque(Real lever_arm, Vec3 n, Vec3 ft_on_a) {
    return (-lever_arm) * cross(n, ft_on_a);
}

}  // namespace hopper
