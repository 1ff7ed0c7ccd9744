#pragma once
#include <cmath>

#include "core/host_device.hpp"
#include "core/vec3.hpp"
#include "physics/material.hpp"
#include "physics/tangential_history.hpp"

namespace hopper {

/// Hertz normal stiffnesses at overlap dn (docs/model.md §3):
/// S_n = 2 Y* sqrt(R* dn) (tangent), k_n = (4/3) Y* sqrt(R* dn) (secant), S_t = 8 G* sqrt(R* dn).
/// The arithmetic is in T (the precision mode's force scalar; the material is kept in double).
template <class T = Real>
struct HertzStiffness {
    T s_n, k_n, k_t;
};
template <class T = Real>
HOPPER_HD inline HertzStiffness<T> hertz_stiffness(const PairMaterial& m, Scalar<T> r_star, Scalar<T> dn) {
    const T a = hd::sqrt(r_star * dn);  // contact radius
    const T y_star = static_cast<T>(m.y_star), g_star = static_cast<T>(m.g_star);
    return {2 * y_star * a, T(4) / 3 * y_star * a, 8 * g_star * a};
}

/// Damping coefficient gamma = 2 sqrt(5/6) |beta| sqrt(S m*) (docs/model.md §3 and §4; with this
/// prefactor the restitution is exactly e when tensile force is allowed, docs/model.md §3).
template <class T = Real>
HOPPER_HD inline T hertz_damping(const PairMaterial& m, Scalar<T> stiffness, Scalar<T> m_star) {
    const T two_sqrt_five_sixths = T(1.8257418583505538);  // 2 sqrt(5/6)
    return two_sqrt_five_sixths * static_cast<T>(m.beta_abs) * hd::sqrt(stiffness * m_star);
}

/// Force of one contact on body a (the partner b feels the opposite force).
template <class T = Real>
struct ContactForce {
    T normal = 0;           ///< F_n, signed: > 0 repulsive [N]
    Vec3T<T> tangential{};  ///< F_t on a [N]
};

/// Hertz-Mindlin contact with tangential history (docs/model.md §3
/// and §4). Conventions (docs/model.md §1): n points from b to a, dn > 0 is the
/// overlap, vr = v_a - v_b, arm_omega = c_a w_a + c_b w_b with lever arms c = R - dn/2.
/// The force on a is F_n n + F_t. With kFriction false the tangential part and the history
/// are absent (xi is not touched and may be null). Everything is computed in T; the stored
/// history xi is in H (double, holding T values: precision modes, docs/architecture.md; or
/// SimdReal, one contact per lane).
template <bool kFriction, class T = Real, class H = Real>
HOPPER_HD HOPPER_FORCE_INLINE ContactForce<T> hertz_mindlin(const PairMaterial& m, Scalar<T> r_star,
                                               Scalar<T> m_star, Vec3T<T> n, Scalar<T> dn,
                                               Vec3T<T> vr, Vec3T<T> arm_omega, Vec3T<Scalar<H>>* xi,
                                               Scalar<T> dt) {
    const HertzStiffness<T> k = hertz_stiffness<T>(m, r_star, dn);
    const T vn = dot(vr, n);
    ContactForce<T> out;
    out.normal = k.k_n * dn - hertz_damping<T>(m, k.s_n, m_star) * vn;
    if (m.clamp_tensile) out.normal = select(out.normal < 0, T(0), out.normal);
    if constexpr (kFriction) {
        const Vec3T<T> vt = vr - vn * n - cross(arm_omega, n);
        Vec3T<T> h = rotate_history_into_plane(vec_cast<T>(*xi), n);
        h += dt * vt;
        const T gamma_t = hertz_damping<T>(m, k.k_t, m_star);
        Vec3T<T> ft = (-k.k_t) * h - gamma_t * vt;
        const T cap = static_cast<T>(m.mu) * select(out.normal > 0, out.normal, T(0));
        if (m.cap_spring_only) coulomb_cap_spring(ft, h, cap, k.k_t);
        else coulomb_cap(ft, h, cap, k.k_t, gamma_t, vt);
        *xi = vec_cast<H>(h);
        out.tangential = ft;
    }
    return out;
}

/// Torque on a body with lever arm c from the tangential force F_t acting on it at its contact
/// point -c n (docs/model.md §1: tau_a = -c_a n x F_t; for b, use c_b and the same F_t of a).
template <class T>
HOPPER_HD inline Vec3T<T> contact_torque(Scalar<T> lever_arm, Vec3T<T> n, Vec3T<T> ft_on_a) {
    return (-lever_arm) * cross(n, ft_on_a);
}

}  // namespace hopper
