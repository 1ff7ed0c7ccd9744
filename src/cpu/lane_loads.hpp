#pragma once
#include <cstdint>

#include "core/simd_real.hpp"
#include "core/vec3.hpp"

namespace hopper {

/// Lane l = v[index[l]]: one particle's field per lane (built in registers, SimdReal::from).
inline SimdReal gather_lanes(const int64_t* index, const Real* v) {
    return SimdReal::from([&](int l) { return v[index[l]]; });
}
inline Vec3T<SimdReal> gather_lanes(const int64_t* index, const Vec3* v) {
    return {SimdReal::from([&](int l) { return v[index[l]].x; }), SimdReal::from([&](int l) { return v[index[l]].y; }),
            SimdReal::from([&](int l) { return v[index[l]].z; })};
}

/// Lane l's component of a vector of lanes.
inline Vec3 lane_of(const Vec3T<SimdReal>& v, int l) { return {v.x[l], v.y[l], v.z[l]}; }

}  // namespace hopper
