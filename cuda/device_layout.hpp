#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/host_device.hpp"
#include "core/vec3.hpp"
#include "physics/particle_forces.hpp"
#include "physics/walls.hpp"
#include "sim/observation.hpp"
#include "sim/stage_machine.hpp"

namespace hopper::cuda {

/// Capacity of one particle's contact row on the GPU (partners within r_i + r_j + skin). A
/// dense pile lists 10 to 20 with a skin of 0.1 d to 0.3 d; more is reported as an error.
constexpr int kMaxRow = 32;

/// Values of the per-particle state byte. Kernels integrate and compute forces for kActive
/// only; a partner is present when its state is kActive, kGhost (another rank's particle,
/// refreshed every step) or kFixed (a glued sphere of a rough floor, physics/particle_forces.hpp);
/// pending particles are never anyone's partner.
enum ParticleState : uint8_t {
    kOut = 0,
    kActive = kMovingParticle,
    kPending = 2,
    kGhost = 3,
    kFixed = kFixedParticle
};

/// A uniform grid of cells over one replica's funnel; every replica has its own copy of it,
/// and the cell key (slot, cell) keeps neighbour search inside a replica. Centres outside are
/// clamped in, which keeps adjacency monotone, so no pair within the cutoff is missed.
struct CellGridSpec {
    Vec3 origin{};
    Real inv_cell = 0;
    int nx = 1, ny = 1, nz = 1;
    uint32_t cells_per_slot = 1;

    HOPPER_HD static int clamp_index(Real t, int n) {
        if (!(t >= 0)) return 0;  // also NaN
        return t >= n ? n - 1 : static_cast<int>(t);
    }
    HOPPER_HD int cx(Real v) const { return clamp_index(floor((v - origin.x) * inv_cell), nx); }
    HOPPER_HD int cy(Real v) const { return clamp_index(floor((v - origin.y) * inv_cell), ny); }
    HOPPER_HD int cz(Real v) const { return clamp_index(floor((v - origin.z) * inv_cell), nz); }
    HOPPER_HD uint32_t cell(int x, int y, int z) const {
        return static_cast<uint32_t>((z * ny + y) * nx + x);
    }
};

/// What differs between the replicas of one pool: the funnel (so a batch may hold several
/// configurations of a sweep) and the stage rules.
struct SlotConfig {
    FunnelGeometry funnel{};
    Real exit_z = 0;
    Real removal_z = 0;
    Real observe_radius = 0;
    StageRules rules{};
};

/// One slot's stage machine and its latest totals; the host reads this block every few
/// hundred steps.
struct SlotStatus {
    StageState stage{};
    Observation last{};
    int64_t layers = 0;     ///< pour batches of the replica
    int64_t layers_in = 0;  ///< batches inserted so far
    int32_t running = 0;    ///< a replica occupies the slot and has not ended
    int32_t device_stages = 0;  ///< the stage machine runs on the device (replica pool)
};

/// Per-slot accumulators of one check (integers; maxima as order-preserving bit patterns).
struct SlotAccum {
    unsigned long long active, in_funnel, energy, nonfinite, escaped;
    unsigned long long near_bits, height_key, speed_bits;
    unsigned long long overlap_bits;  ///< deepest contact over the radius (non-negative double)
    unsigned long long potential;     ///< potential-energy sum (two's complement of an int64)
    unsigned long long exits_step;  ///< exits of the current step
};

/// Pool-wide control words.
struct Control {
    unsigned long long max_disp2_bits;  ///< largest squared displacement since the rebuild
    int force_rebuild;                  ///< set when particles entered (or a slot was filled)
    int rebuild;                        ///< the decision of the current step
    int parity;                         ///< which of the two row buffers is current
    int overflow;                       ///< a row ran out of room
    long long rebuilds;
    unsigned blocks_done;               ///< blocks of the kick-drift kernel done this step
    unsigned long long last_disp2_bits; ///< the largest squared displacement of the last step
    unsigned long long exits_total;     ///< exits counted since the engine started
};

/// The bit pattern of a double and back (host and device).
HOPPER_HD inline unsigned long long double_bits(Real v) {
#ifdef __CUDA_ARCH__
    return static_cast<unsigned long long>(__double_as_longlong(v));
#else
    unsigned long long b;
    std::memcpy(&b, &v, sizeof b);
    return b;
#endif
}
HOPPER_HD inline Real bits_double(unsigned long long b) {
#ifdef __CUDA_ARCH__
    return __longlong_as_double(static_cast<long long>(b));
#else
    Real v;
    std::memcpy(&v, &b, sizeof v);
    return v;
#endif
}

/// Order-preserving map of a double onto unsigned integers, for atomicMax of either sign
/// (non-negative doubles already order as their plain bit patterns).
HOPPER_HD inline unsigned long long ordered_key(Real v) {
    const unsigned long long b = double_bits(v);
    return (b >> 63) ? ~b : b | 0x8000000000000000ull;
}
HOPPER_HD inline Real ordered_value(unsigned long long key) {
    return bits_double((key >> 63) ? key & 0x7fffffffffffffffull : ~key);
}

/// Accumulators of a check with nothing observed yet.
HOPPER_HD inline SlotAccum empty_accum() {
    SlotAccum a{};
    a.height_key = ordered_key(Real(-1e300));
    return a;
}

/// The Observation a slot's accumulators stand for.
HOPPER_HD inline Observation observation_of(const SlotAccum& a) {
    Observation o;
    o.active = static_cast<int64_t>(a.active);
    o.in_funnel = static_cast<int64_t>(a.in_funnel);
    o.kinetic_energy = static_cast<int64_t>(a.energy);
    o.potential_energy = static_cast<int64_t>(a.potential);
    o.nonfinite = static_cast<int64_t>(a.nonfinite);
    o.escaped = static_cast<int64_t>(a.escaped);
    o.max_speed_near_orifice = bits_double(a.near_bits);
    o.max_height = ordered_value(a.height_key);
    o.max_speed = bits_double(a.speed_bits);
    o.max_overlap = bits_double(a.overlap_bits);
    return o;
}

}  // namespace hopper::cuda
