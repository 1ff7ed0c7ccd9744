#pragma once
// The kernels of a step: the fused kick-drift with the step's end, the forces, the last kick.
#include "cuda/device_view.cuh"
#include "physics/particle_step.hpp"

namespace hopper::cuda {

namespace kernels {

__device__ inline Real warp_max(Real v) {
    for (int o = 16; o > 0; o /= 2) v = fmax(v, __shfl_down_sync(0xffffffffu, v, o));
    return v;
}

/// The end of a step, run by one block after every block's exits and displacements are in:
/// per-slot step counters and exits, then the rebuild decision for the whole pool (read and
/// reset with atomics, which see every block's updates).
template <class V>
__device__ void end_step(V& d, cudaGraphConditionalHandle handle, int use_handle) {
    for (int s = threadIdx.x; s < d.slots; s += blockDim.x) {
        SlotStatus& st = d.status[s];
        const unsigned long long e = atomicExch(&d.accum[s].exits_step, 0ull);
        if (e > 0) atomicAdd(&d.control->exits_total, e);
        if (st.running) st.stage.counters.end_step(static_cast<int64_t>(e));
    }
    if (threadIdx.x == 0) {
        Control& k = *d.control;
        const unsigned long long bits = atomicExch(&k.max_disp2_bits, 0ull);
        k.last_disp2_bits = bits;
        const Real disp2 = bits_double(bits);
        const int rebuild = k.force_rebuild || needs_rebuild(disp2, d.skin);
        k.rebuild = rebuild;
        k.blocks_done = 0;
        if (use_handle) cudaGraphSetConditional(handle, rebuild ? 1u : 0u);
    }
}

/// First half kick and drift; pending particles whose batch has entered become active; exits
/// below the orifice are counted per slot; the largest displacement since the last rebuild
/// is reduced for the rebuild decision, which the last block takes (end_step). With kAfterStep the previous step's second half kick
/// comes first, fused (the same operations in the same order as the kick kernel, so the bits
/// are those of two launches).
template <class FS, bool kAfterStep, class V>
__global__ void kick_drift(V d, cudaGraphConditionalHandle handle, int use_handle) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    Real disp2 = 0;
    if (i < d.total) {
        const int64_t slot = i / d.n;
        const SlotStatus& st = d.status[slot];
        uint8_t s = d.active[i];
        if constexpr (kAfterStep) {
            if (st.running && s == kActive)
                second_half<FS>(
                    verlet_particle<FS>(d, i, d.position[i], d.velocity[i], FS::kFriction ? &d.omega[i] : nullptr),
                    d.fp.dt);
        }
        if (st.running && s == kPending && d.id[i] < st.stage.inserted) {
            s = kActive;
            d.active[i] = kActive;
        }
        if (st.running && s == kActive) {
            Vec3 x = d.position[i], v = d.velocity[i], w = FS::kFriction ? d.omega[i] : Vec3{};
            uint8_t exited = d.exited[i];
            const SlotConfig& c = d.config[slot];
            const Passage passage =
                first_half<FS>(verlet_particle<FS>(d, i, x, v, &w), d.fp.dt, {c.exit_z, c.removal_z}, exited);
            d.position[i] = x;
            d.velocity[i] = v;
            if constexpr (FS::kFriction) d.omega[i] = w;
            if (passage.exited_now) {
                d.exited[i] = 1;
                atomicAdd(&d.accum[slot].exits_step, 1ull);
            }
            if (passage.removed) d.active[i] = kOut;  // out of the simulation from this step on
            else disp2 = norm2(x - d.ref[i]);
        }
    }
    disp2 = warp_max(disp2);
    if ((threadIdx.x & 31) == 0 && disp2 > 0)
        atomicMax(&d.control->max_disp2_bits, double_bits(disp2));
    // the last block to get here ends the step (one kernel node less per step)
    __shared__ bool last;
    __threadfence();
    __syncthreads();
    if (threadIdx.x == 0) last = atomicAdd(&d.control->blocks_done, 1u) == gridDim.x - 1;
    __syncthreads();
    if (last) end_step(d, handle, use_handle);
}

template <int G>
using Lanes = std::conditional_t<G == 1, SingleLane, WarpLanes<G>>;

template <int G>
__device__ Lanes<G> lanes_of_thread(unsigned thread) {
    if constexpr (G == 1) return SingleLane{};
    else return WarpLanes<G>::of_thread(thread);
}

/// Forces and torques: G lanes per particle share its row (the particles are stored in cell
/// order, so a warp's loads are close together), summed by particle_forces, the function the
/// CPU loop calls, in the CPU's order (pairs oriented by id). Many lanes hide the latency of a
/// small scene; one lane per particle moves the fewest bytes in a full pool.
#if HOPPER_FORCES_MIN_BLOCKS > 0
// fewer registers per thread, more warps in flight to hide the partners' load latency: the
// friction kernel takes 106 registers unbounded (4 blocks of 128 per SM), 96 with 5 blocks
// (CMake HOPPER_CUDA_FORCES_MIN_BLOCKS; a few bytes spilled, the same arithmetic)
#define HOPPER_FORCES_BOUNDS __launch_bounds__(kBlock, HOPPER_FORCES_MIN_BLOCKS)
#else
#define HOPPER_FORCES_BOUNDS
#endif

template <class FS, int G, class V>
__global__ void HOPPER_FORCES_BOUNDS forces(V d) {
    // G lanes per particle; the arrays are in cell order, so neighbours are close in memory
    const int64_t i = (blockIdx.x * int64_t(blockDim.x) + threadIdx.x) / G;
    if (i >= d.total) return;
    if (d.active[i] != kActive) return;
    const int64_t slot = i / d.n;
    const SlotStatus& st = d.status[slot];
    if (!st.running) return;
    const int cur = d.control->parity;
    const ParticleView p = view_of(d);
    const RowView row{d.partner[cur], FS::kFriction ? d.history[cur] : nullptr, i, d.total,
                      d.count[cur][i]};
    const WallHistoryView wall{FS::kFriction ? d.wall_history + i : nullptr, d.total};
    const Lanes<G> lanes = lanes_of_thread<G>(threadIdx.x);
    const ForceTorque ft = particle_forces<FS>(d.fp, d.config[slot].funnel,
                                               st.stage.baffle_closed, p, i, row, wall, lanes);
    if (lanes.rank() != 0) return;
    d.force[i] = ft.force;
    if constexpr (FS::kFriction) d.torque[i] = ft.torque;
}

template <class FS, class V>
__global__ void kick(V d) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (i >= d.total || d.active[i] != kActive || !d.status[i / d.n].running) return;
    second_half<FS>(verlet_particle<FS>(d, i, d.position[i], d.velocity[i], FS::kFriction ? &d.omega[i] : nullptr),
                    d.fp.dt);
}

}  // namespace kernels

}  // namespace hopper::cuda
