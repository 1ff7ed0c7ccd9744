#pragma once
// Host only: GCC vector extensions (scalar_math.hpp includes this outside CUDA builds).
#include <cstddef>
#include <utility>

namespace hopper {

/// The number of pairs that the CPU's contact loop evaluates side by side.
constexpr int kLanes = 4;

/// Four doubles, one per pair, on which the physics headers' templates run as on a scalar: each
/// operation rounds every lane exactly as the scalar operation would (IEEE, no contraction:
/// -ffp-contract=off), so a lane's result has the bits of the scalar code's. The compiler maps
/// it to the widest vector registers the build targets (two SSE2 halves on plain x86-64).
struct Lanes {
    using Vector = double __attribute__((vector_size(kLanes * sizeof(double))));
    Vector v;

    Lanes() : v{} {}
    Lanes(double s) : v(Vector{} + s) {}  // NOLINT: a literal or a material constant in every lane
    explicit Lanes(Vector x) : v(x) {}

    /// Lane l = value(l): built in registers (lanes stored one by one and read back whole
    /// would stall on store forwarding).
    template <class F>
    static Lanes from(F&& value) {
        return [&]<std::size_t... l>(std::index_sequence<l...>) {
            return Lanes(Vector{value(static_cast<int>(l))...});
        }(std::make_index_sequence<kLanes>{});
    }

    double operator[](int lane) const { return v[lane]; }

    Lanes& operator+=(Lanes b) { v += b.v; return *this; }
    Lanes& operator-=(Lanes b) { v -= b.v; return *this; }
};

/// Per-lane truth values (all bits set or clear) from comparing Lanes.
struct LaneMask {
    using Vector = long long __attribute__((vector_size(kLanes * sizeof(long long))));
    Vector m;
};

inline Lanes operator+(Lanes a, Lanes b) { return Lanes(a.v + b.v); }
inline Lanes operator-(Lanes a, Lanes b) { return Lanes(a.v - b.v); }
inline Lanes operator*(Lanes a, Lanes b) { return Lanes(a.v * b.v); }
inline Lanes operator/(Lanes a, Lanes b) { return Lanes(a.v / b.v); }
inline Lanes operator-(Lanes a) { return Lanes(-a.v); }
inline LaneMask operator<(Lanes a, Lanes b) { return {a.v < b.v}; }
inline LaneMask operator<=(Lanes a, Lanes b) { return {a.v <= b.v}; }
inline LaneMask operator>(Lanes a, Lanes b) { return {a.v > b.v}; }
inline LaneMask operator==(Lanes a, Lanes b) { return {a.v == b.v}; }
inline LaneMask operator!(LaneMask a) { return {a.m == 0}; }

/// a where c holds, else b, lane by lane (the scalar select's ternary).
/// Bitwise (the mask's lanes are all ones or all zeros), which compiles to and/andnot/or on any
/// x86-64, where a vector ?: becomes a branch per lane.
inline Lanes select(LaneMask c, Lanes a, Lanes b) {
    using Bits = LaneMask::Vector;
    return Lanes(reinterpret_cast<Lanes::Vector>((reinterpret_cast<Bits>(a.v) & c.m) |
                                                 (reinterpret_cast<Bits>(b.v) & ~c.m)));
}
/// Whether c holds in some lane: a branch that lanes skip only when none needs it.
inline bool any(LaneMask c) {
    for (int l = 0; l < kLanes; ++l)
        if (c.m[l]) return true;
    return false;
}

namespace hd {
inline Lanes sqrt(Lanes x) {
    Lanes r;
    for (int l = 0; l < kLanes; ++l) r.v[l] = __builtin_sqrt(x.v[l]);
    return r;
}
}  // namespace hd

}  // namespace hopper
