#pragma once
#include <cmath>

#include "core/host_device.hpp"

namespace hopper {

/// Floating-point type of positions, velocities and the integration (double is the reference).
using Real = double;

/// A 3-vector of plain values, usable in host and device code.
struct Vec3 {
    Real x = 0, y = 0, z = 0;
};

HOPPER_HD inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
HOPPER_HD inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
HOPPER_HD inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
HOPPER_HD inline Vec3 operator*(Real s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
HOPPER_HD inline Vec3 operator*(Vec3 a, Real s) { return {s * a.x, s * a.y, s * a.z}; }
HOPPER_HD inline Vec3& operator+=(Vec3& a, Vec3 b) {
    a.x += b.x;
    a.y += b.y;
    a.z += b.z;
    return a;
}
HOPPER_HD inline Vec3& operator-=(Vec3& a, Vec3 b) {
    a.x -= b.x;
    a.y -= b.y;
    a.z -= b.z;
    return a;
}
HOPPER_HD inline Real dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
HOPPER_HD inline Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
HOPPER_HD inline Real norm2(Vec3 a) { return dot(a, a); }
HOPPER_HD inline Real norm(Vec3 a) { return sqrt(dot(a, a)); }

}  // namespace hopper
