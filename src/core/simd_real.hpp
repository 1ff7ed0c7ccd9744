#pragma once
// Host only: GCC vector extensions (scalar_math.hpp includes this outside CUDA builds).
#include <cstddef>
#include <utility>

namespace hopper {

/// The number of pairs that the CPU's contact loop evaluates side by side (4: one AVX2
/// register; 8 measured slower, on AVX2 and on AVX-512).
constexpr int kLanes = 4;

/// kLanes doubles, one per pair, on which the physics headers' templates run as on a scalar:
/// each operation rounds every lane exactly as the scalar operation would (IEEE, no
/// contraction: -ffp-contract=off), so a lane's result has the bits of the scalar code's. The
/// compiler maps it to the vector registers the code is compiled for (two SSE2 halves on plain
/// x86-64, one register with AVX2: cpu/pair_lanes.cpp).
struct SimdReal {
    using Vector = double __attribute__((vector_size(kLanes * sizeof(double))));
    Vector v;

    SimdReal() : v{} {}
    SimdReal(double s) : v(Vector{} + s) {}  // NOLINT: a literal or a material constant in every lane
    explicit SimdReal(Vector x) : v(x) {}

    /// Lane l = value(l): built in registers (lanes stored one by one and read back whole
    /// would stall on store forwarding).
    template <class F>
    static SimdReal from(F&& value) {
        return [&]<std::size_t... l>(std::index_sequence<l...>) {
            return SimdReal(Vector{value(static_cast<int>(l))...});
        }(std::make_index_sequence<kLanes>{});
    }

    double operator[](int lane) const { return v[lane]; }

    SimdReal& operator+=(SimdReal b) { v += b.v; return *this; }
    SimdReal& operator-=(SimdReal b) { v -= b.v; return *this; }
};

/// Per-lane truth values (all bits set or clear) from comparing SimdReal.
struct SimdMask {
    using Vector = long long __attribute__((vector_size(kLanes * sizeof(long long))));
    Vector m;
};

inline SimdReal operator+(SimdReal a, SimdReal b) { return SimdReal(a.v + b.v); }
inline SimdReal operator-(SimdReal a, SimdReal b) { return SimdReal(a.v - b.v); }
inline SimdReal operator*(SimdReal a, SimdReal b) { return SimdReal(a.v * b.v); }
inline SimdReal operator/(SimdReal a, SimdReal b) { return SimdReal(a.v / b.v); }
inline SimdReal operator-(SimdReal a) { return SimdReal(-a.v); }
inline SimdMask operator<(SimdReal a, SimdReal b) { return {a.v < b.v}; }
inline SimdMask operator<=(SimdReal a, SimdReal b) { return {a.v <= b.v}; }
inline SimdMask operator>(SimdReal a, SimdReal b) { return {a.v > b.v}; }
inline SimdMask operator==(SimdReal a, SimdReal b) { return {a.v == b.v}; }
inline SimdMask operator!(SimdMask a) { return {a.m == 0}; }

/// a where c holds, else b, lane by lane (the scalar select's ternary).
/// Bitwise (the mask's lanes are all ones or all zeros), which compiles to and/andnot/or on any
/// x86-64, where a vector ?: becomes a branch per lane.
inline SimdReal select(SimdMask c, SimdReal a, SimdReal b) {
    using Bits = SimdMask::Vector;
    return SimdReal(reinterpret_cast<SimdReal::Vector>((reinterpret_cast<Bits>(a.v) & c.m) |
                                                 (reinterpret_cast<Bits>(b.v) & ~c.m)));
}
/// Whether c holds in some lane: a branch that lanes skip only when none needs it.
inline bool any(SimdMask c) {
    for (int l = 0; l < kLanes; ++l)
        if (c.m[l]) return true;
    return false;
}

namespace hd {
inline SimdReal sqrt(SimdReal x) {
    SimdReal r;
    for (int l = 0; l < kLanes; ++l) r.v[l] = __builtin_sqrt(x.v[l]);
    return r;
}
}  // namespace hd

}  // namespace hopper
