#pragma once
#include <cmath>
#include <type_traits>

#include "core/host_device.hpp"

/// The math functions the physics headers call, overloaded on float and double so that a
/// float computation stays in float on the host as on the device (unqualified ::sqrt would
/// promote a float to double on the host only).
namespace hopper::hd {

HOPPER_HD inline double sqrt(double x) { return ::sqrt(x); }
HOPPER_HD inline float sqrt(float x) { return ::sqrtf(x); }
HOPPER_HD inline double fmax(double a, double b) { return ::fmax(a, b); }
HOPPER_HD inline float fmax(float a, float b) { return ::fmaxf(a, b); }
HOPPER_HD inline double fmin(double a, double b) { return ::fmin(a, b); }
HOPPER_HD inline float fmin(float a, float b) { return ::fminf(a, b); }

}  // namespace hopper::hd

namespace hopper {

/// a if c, else b: the branch-free form in which the physics headers choose, so that the same
/// code runs on a scalar and, on the CPU, on SimdReal (core/simd_real.hpp) with a mask per lane.
template <class T>
    requires std::is_floating_point_v<T>
HOPPER_HD inline T select(bool c, T a, T b) {
    return c ? a : b;
}
/// Whether c holds (for SimdReal: in some lane).
HOPPER_HD inline bool any(bool c) { return c; }

}  // namespace hopper

#if !defined(__CUDACC__)
#include "core/simd_real.hpp"
#endif
