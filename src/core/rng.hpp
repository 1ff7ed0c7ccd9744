#pragma once
#include <cstdint>

#include "core/host_device.hpp"

namespace hopper {

/// What a random draw is for; part of the counter so that streams never overlap.
enum class RngPurpose : uint32_t { InsertPosition = 1, InsertVelocity = 2, Bench = 3 };

/// Counter-based generator Philox4x32-10 (Salmon et al., SC'11, "Parallel random numbers:
/// as easy as 1, 2, 3"). A draw is a pure function of (key, counter): the key is the seed,
/// the counter is (replica, particle, purpose, draw index). No shared state, so the numbers a
/// particle gets do not depend on which thread, rank or batch slot produced them.
struct Philox4x32 {
    uint32_t v[4];
};

HOPPER_HD inline void philox_mulhilo(uint32_t a, uint32_t b, uint32_t& hi, uint32_t& lo) {
    const uint64_t p = static_cast<uint64_t>(a) * b;
    hi = static_cast<uint32_t>(p >> 32);
    lo = static_cast<uint32_t>(p);
}

HOPPER_HD inline Philox4x32 philox4x32_10(uint64_t seed, uint32_t c0, uint32_t c1, uint32_t c2,
                                          uint32_t c3) {
    uint32_t k0 = static_cast<uint32_t>(seed), k1 = static_cast<uint32_t>(seed >> 32);
    uint32_t x0 = c0, x1 = c1, x2 = c2, x3 = c3;
    for (int round = 0; round < 10; ++round) {
        uint32_t hi0, lo0, hi1, lo1;
        philox_mulhilo(0xD2511F53u, x0, hi0, lo0);
        philox_mulhilo(0xCD9E8D57u, x2, hi1, lo1);
        x0 = hi1 ^ x1 ^ k0;
        x1 = lo1;
        x2 = hi0 ^ x3 ^ k1;
        x3 = lo0;
        k0 += 0x9E3779B9u;
        k1 += 0xBB67AE85u;
    }
    return {{x0, x1, x2, x3}};
}

/// Maps 32 random bits to a double in [0, 1).
HOPPER_HD inline double uniform01(uint32_t bits) { return bits * (1.0 / 4294967296.0); }

/// Four uniform numbers in [0, 1) for (seed; replica, particle, purpose, draw).
struct Uniform4 {
    double u[4];
};
HOPPER_HD inline Uniform4 random_uniform4(uint64_t seed, uint32_t replica, uint32_t particle,
                                          RngPurpose purpose, uint32_t draw) {
    const Philox4x32 r =
        philox4x32_10(seed, replica, particle, (static_cast<uint32_t>(purpose) << 24) ^ draw, 0);
    return {{uniform01(r.v[0]), uniform01(r.v[1]), uniform01(r.v[2]), uniform01(r.v[3])}};
}

}  // namespace hopper
