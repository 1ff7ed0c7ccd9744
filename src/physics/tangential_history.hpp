#pragma once
#include "core/host_device.hpp"
#include "core/vec3.hpp"

namespace hopper {

/// Brings a stored tangential displacement xi into the tangent plane of the current normal n
/// and restores its length (project and rescale; LAMMPS gk_rotate_rescale_vec, Luding 2008
/// eq. 17; docs/model.md §4 step 1). Keeps |xi| exact under rigid rotation of the pair
/// (docs/validation.md V-11), unlike projection alone, which shrinks it by cos(angle) each step.
template <class T = Real>
HOPPER_HD HOPPER_FORCE_INLINE Vec3T<T> rotate_history_into_plane(Vec3T<T> xi, Vec3T<T> n) {
    const T len2 = norm2(xi);
    const Vec3T<T> projected = xi - dot(xi, n) * n;
    const T plen2 = norm2(projected);
    // xi = 0 stays as it is; xi parallel to n leaves no tangential direction (0/0 is discarded)
    const Vec3T<T> rescaled = hd::sqrt(len2 / plen2) * projected;
    return select(len2 == T(0), xi, select(plen2 == T(0), Vec3T<T>{}, rescaled));
}

/// Coulomb cap of the total tangential force (docs/model.md §4, step 3, the total cap):
/// if |F_t| > cap, scale F_t onto the cone and store in xi only the elastic part,
/// xi = -(F_t + gamma_t v_t) / k_t, so |F_t| <= mu max(F_n, 0) holds exactly.
template <class T>
HOPPER_HD HOPPER_FORCE_INLINE void coulomb_cap(Vec3T<T>& ft, Vec3T<T>& xi, Scalar<T> cap, Scalar<T> kt,
                                  Scalar<T> gamma_t, Vec3T<T> vt) {
    const T ft2 = norm2(ft);
    const auto slides = !(ft2 <= cap * cap);
    if (!any(slides)) return;
    const auto no_cap = cap <= T(0);
    const Vec3T<T> ft_capped = select(no_cap, Vec3T<T>{}, (cap / hd::sqrt(ft2)) * ft);
    const Vec3T<T> xi_capped =
        select(no_cap, (-gamma_t / kt) * vt, (T(-1) / kt) * (ft_capped + gamma_t * vt));
    ft = select(slides, ft_capped, ft);
    xi = select(slides, xi_capped, xi);
}

/// Coulomb cap on the spring part only (docs/model.md §4, spring cap, the LIGGGHTS convention): while
/// |k_t xi| <= cap the contact sticks and F_t keeps its dashpot (-k_t xi - gamma_t v_t, which
/// may exceed the cap for a moment); beyond it the contact slides: xi is scaled back onto the
/// cone and F_t = -k_t xi, exactly mu F_n against the accumulated slip, no dashpot.
template <class T>
HOPPER_HD HOPPER_FORCE_INLINE void coulomb_cap_spring(Vec3T<T>& ft, Vec3T<T>& xi, Scalar<T> cap, Scalar<T> kt) {
    const Vec3T<T> spring = (-kt) * xi;
    const T spring2 = norm2(spring);
    const auto slides = !(spring2 <= cap * cap);
    if (!any(slides)) return;
    const auto no_cap = cap <= T(0);
    const T scale = cap / hd::sqrt(spring2);
    ft = select(slides, select(no_cap, Vec3T<T>{}, scale * spring), ft);
    xi = select(slides, select(no_cap, Vec3T<T>{}, scale * xi), xi);
}

}  // namespace hopper
