#pragma once
// The launch functions of cuda/engine_kernels.hpp, included by one engine_kernels_<precision>.cu
// per precision mode, which instantiates that mode's feature sets (HOPPER_INSTANTIATE_KERNELS).
#include <cub/device/device_radix_sort.cuh>

#include "cuda/check_kernels.cuh"
#include "cuda/cuda_check.hpp"
#include "cuda/engine_kernels.hpp"
#include "cuda/halo_kernels.cuh"
#include "cuda/rebuild_kernels.cuh"
#include "cuda/step_kernels.cuh"

namespace hopper::cuda {

template <class FS>
std::size_t EngineKernels<FS>::sort_temp_bytes(const DeviceView& d, int key_bits, cudaStream_t stream) {
    std::size_t bytes = 0;
    HOPPER_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, bytes, d.key, d.key_sorted, d.idx,
                                                      d.idx_sorted, static_cast<int>(d.total), 0,
                                                      key_bits, stream));
    return bytes;
}

template <class FS>
void EngineKernels<FS>::rebuild(const DeviceView& d, std::size_t sort_temp_bytes, int key_bits,
                                cudaStream_t stream) {
    const int g = blocks_for(d.total);
    const std::size_t P = static_cast<std::size_t>(d.total);
    kernels::cell_keys<<<g, kBlock, 0, stream>>>(d);
    HOPPER_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(d.sort_temp, sort_temp_bytes, d.key,
                                                      d.key_sorted, d.idx, d.idx_sorted,
                                                      static_cast<int>(d.total), 0, key_bits, stream));
    // the particles move into cell order (each slot stays in its own range); the old rows stay
    // where they were and are read through the old positions and old ids
    HOPPER_CUDA_CHECK(cudaMemcpyAsync(d.id_old, d.id, P * sizeof(int64_t), cudaMemcpyDeviceToDevice, stream));
    kernels::gather<<<g, kBlock, 0, stream>>>(d.id_old, d.id, d.idx_sorted, d.total);
    // each field plane through the scratch buffer, so a captured graph's pointers stay fixed
    const auto into_cell_order = [&](const FieldInfo& f, auto* field) {
        if (!f.present(FS::kFriction)) return;
        using T = std::remove_pointer_t<decltype(field)>;
        T* scratch = reinterpret_cast<T*>(d.scratch);
        for (int s = 0; s < f.width; ++s) {
            kernels::gather<<<g, kBlock, 0, stream>>>(field + s * P, scratch, d.idx_sorted, d.total);
            HOPPER_CUDA_CHECK(cudaMemcpyAsync(field + s * P, scratch, P * sizeof(T),
                                              cudaMemcpyDeviceToDevice, stream));
        }
    };
    for_each_field(into_cell_order, static_cast<const ParticleFields<DevicePtr>&>(d));
    const std::size_t keys = std::size_t(d.slots) * d.grid.cells_per_slot;
    HOPPER_CUDA_CHECK(cudaMemsetAsync(d.cell_start, 0, keys * sizeof(int32_t), stream));
    HOPPER_CUDA_CHECK(cudaMemsetAsync(d.cell_end, 0, keys * sizeof(int32_t), stream));
    kernels::cell_bounds<<<g, kBlock, 0, stream>>>(d);
    kernels::build_rows<FS><<<g, kBlock, 0, stream>>>(d);
    kernels::finish_rebuild<<<1, 1, 0, stream>>>(d);
}

template <class FS>
void EngineKernels<FS>::kick_drift(const DeviceView& d, bool after_step, cudaGraphConditionalHandle handle,
                                   int use_handle, cudaStream_t stream) {
    const int g = blocks_for(d.total);
    if (after_step) kernels::kick_drift<FS, true><<<g, kBlock, 0, stream>>>(d, handle, use_handle);
    else kernels::kick_drift<FS, false><<<g, kBlock, 0, stream>>>(d, handle, use_handle);
}

template <class FS>
void EngineKernels<FS>::forces(const DeviceView& d, int lanes, cudaStream_t stream) {
    const int g = blocks_for(d.total * lanes);
    switch (lanes) {
        case 1: kernels::forces<FS, 1><<<g, kBlock, 0, stream>>>(d); break;
        case 4: kernels::forces<FS, 4><<<g, kBlock, 0, stream>>>(d); break;
        default: kernels::forces<FS, 8><<<g, kBlock, 0, stream>>>(d); break;
    }
}

template <class FS>
void EngineKernels<FS>::kick(const DeviceView& d, cudaStream_t stream) {
    kernels::kick<FS><<<blocks_for(d.total), kBlock, 0, stream>>>(d);
}

template <class FS>
void EngineKernels<FS>::checks(const DeviceView& d, cudaStream_t stream) {
    kernels::observe<FS><<<blocks_for(d.total), kBlock, 0, stream>>>(d);
    kernels::stage_check<<<blocks_for(d.slots), kBlock, 0, stream>>>(d);
    if constexpr (FS::kFriction)
        kernels::drop_baffle_histories<FS><<<blocks_for(d.total), kBlock, 0, stream>>>(d, -1);
}

template <class FS>
void EngineKernels<FS>::drop_baffle_histories(const DeviceView& d, int slot, cudaStream_t stream) {
    kernels::drop_baffle_histories<FS><<<blocks_for(d.total), kBlock, 0, stream>>>(d, slot);
}

template <class FS>
void EngineKernels<FS>::pack_ghosts(const DeviceView& d, const int32_t* idx, int64_t count,
                                    Update* out, cudaStream_t stream) {
    kernels::pack_ghosts<FS><<<blocks_for(count), kBlock, 0, stream>>>(d, idx, count, out);
}

template <class FS>
void EngineKernels<FS>::unpack_ghosts(const DeviceView& d, const int32_t* idx, int64_t count,
                                      const Update* in, cudaStream_t stream) {
    kernels::unpack_ghosts<FS><<<blocks_for(count), kBlock, 0, stream>>>(d, idx, count, in);
}

}  // namespace hopper::cuda

#define HOPPER_INSTANTIATE_KERNELS(P)                          \
    template struct EngineKernels<FeatureSet<true, true, P>>;  \
    template struct EngineKernels<FeatureSet<true, false, P>>; \
    template struct EngineKernels<FeatureSet<false, true, P>>; \
    template struct EngineKernels<FeatureSet<false, false, P>>;
