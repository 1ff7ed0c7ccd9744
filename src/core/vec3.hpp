#pragma once
#include <type_traits>

#include "core/host_device.hpp"
#include "core/scalar_math.hpp"

namespace hopper {

/// Floating-point type of every stored value: positions, velocities, forces and histories are
/// kept in double whatever the precision mode; a mode changes the arithmetic (physics headers
/// templated on the scalar T) and so which values the state takes, not the storage.
using Real = double;

/// A 3-vector of plain values of scalar T, usable in host and device code.
template <class T>
struct Vec3T {
    T x = 0, y = 0, z = 0;
};
using Vec3 = Vec3T<Real>;

/// A scalar argument that takes part in no template deduction: `2 * v` with a Vec3T<float> v
/// multiplies in float, and literals never decide the arithmetic.
template <class T>
using Scalar = std::type_identity_t<T>;

/// The same vector in scalar U (rounded to nearest when U is narrower).
template <class U, class T>
HOPPER_HD inline Vec3T<U> vec_cast(Vec3T<T> a) {
    return {static_cast<U>(a.x), static_cast<U>(a.y), static_cast<U>(a.z)};
}

template <class T>
HOPPER_HD inline Vec3T<T> operator+(Vec3T<T> a, Vec3T<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T>
HOPPER_HD inline Vec3T<T> operator-(Vec3T<T> a, Vec3T<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T>
HOPPER_HD inline Vec3T<T> operator-(Vec3T<T> a) { return {-a.x, -a.y, -a.z}; }
template <class T>
HOPPER_HD inline Vec3T<T> operator*(Scalar<T> s, Vec3T<T> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T>
HOPPER_HD inline Vec3T<T> operator*(Vec3T<T> a, Scalar<T> s) { return {s * a.x, s * a.y, s * a.z}; }
template <class T>
HOPPER_HD inline Vec3T<T>& operator+=(Vec3T<T>& a, Vec3T<T> b) {
    a.x += b.x;
    a.y += b.y;
    a.z += b.z;
    return a;
}
template <class T>
HOPPER_HD inline Vec3T<T>& operator-=(Vec3T<T>& a, Vec3T<T> b) {
    a.x -= b.x;
    a.y -= b.y;
    a.z -= b.z;
    return a;
}
template <class T>
HOPPER_HD inline T dot(Vec3T<T> a, Vec3T<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T>
HOPPER_HD inline Vec3T<T> cross(Vec3T<T> a, Vec3T<T> b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// a if c, else b, component by component (c a bool, or a SimdMask for Vec3T<SimdReal>).
template <class M, class T>
HOPPER_HD inline Vec3T<T> select(M c, Vec3T<T> a, Vec3T<T> b) {
    return {select(c, a.x, b.x), select(c, a.y, b.y), select(c, a.z, b.z)};
}
template <class T>
HOPPER_HD inline T norm2(Vec3T<T> a) { return dot(a, a); }
template <class T>
HOPPER_HD inline T norm(Vec3T<T> a) { return hd::sqrt(dot(a, a)); }

}  // namespace hopper
