#pragma once
// A decomposition's kernels: the ghost refresh packed for another rank and taken in from one.
#include "cuda/device_view.cuh"

namespace hopper::cuda {

namespace kernels {

/// The listed particles' refresh for another rank: their fields of FieldHalo::kEveryStep
/// (state/particle_record.hpp). A sent particle is owned, so its state is kActive or kOut.
template <class FS, class V>
__global__ void pack_ghosts(V d, const int32_t* idx, int64_t count, GhostUpdate<FS::kFriction>* out) {
    const int64_t k = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (k >= count) return;
    pack_halo(d, idx[k], d.total, out[k]);
}

/// Another rank's refresh written into its ghosts here: present ones take the state kGhost.
template <class FS, class V>
__global__ void unpack_ghosts(V d, const int32_t* idx, int64_t count, const GhostUpdate<FS::kFriction>* in) {
    const int64_t k = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (k >= count) return;
    const int32_t i = idx[k];
    unpack_halo(in[k], d, i, d.total);
    d.active[i] = d.active[i] == kActive ? kGhost : kOut;
}

}  // namespace kernels

}  // namespace hopper::cuda
