#pragma once
#include "physics/particle_forces.hpp"

namespace hopper::cuda {

/// G consecutive lanes of one warp (G a power of two, at most 32) that evaluate one particle's
/// contacts together (particle_forces' Lanes): `from` broadcasts lane k's contribution to the
/// group with register shuffles, so no shared memory is needed. Every lane of the group must
/// call `from` the same number of times; they do, since they share the particle and its row.
template <int G>
struct WarpLanes {
    static_assert(G >= 1 && G <= 32 && (G & (G - 1)) == 0, "G must be a power of two <= 32");
    unsigned mask;  ///< the group's lanes in the warp
    int lane;       ///< this thread's rank in the group

    __device__ static WarpLanes of_thread(unsigned thread) {
        const unsigned warp_lane = thread & 31u;
        const unsigned first = warp_lane & ~unsigned(G - 1);
        const unsigned bits = G == 32 ? 0xffffffffu : ((1u << G) - 1u) << first;
        return {bits, static_cast<int>(warp_lane - first)};
    }
    __device__ int size() const { return G; }
    __device__ int rank() const { return lane; }
    __device__ Real shfl(Real v, int k) const { return __shfl_sync(mask, v, k, G); }
    __device__ Vec3 shfl(Vec3 v, int k) const { return {shfl(v.x, k), shfl(v.y, k), shfl(v.z, k)}; }
    __device__ Contribution from(const Contribution& mine, int k) const {
        Contribution c;
        c.touching = __shfl_sync(mask, static_cast<int>(mine.touching), k, G) != 0;
        if (!c.touching) return c;  // the same broadcast value on every lane of the group
        c.force = shfl(mine.force, k);
        c.torque = shfl(mine.torque, k);
        return c;
    }
};

}  // namespace hopper::cuda
