#pragma once
// The DeviceEngine's kernels as the host calls them: each launch function takes the engine's
// DeviceView and its stream and enqueues one or a few kernels (as inside a graph capture, where
// most of them run). Defined in cuda/engine_kernels.cuh, compiled by nvcc once per precision
// mode (engine_kernels_<precision>.cu); the engine's host code (engine_*.hpp) is compiled by
// the host compiler and sees only these declarations.
#include <cuda_runtime_api.h>

#include <cstddef>
#include <cstdint>

#include "cuda/device_layout.hpp"

namespace hopper::cuda {

struct DeviceView;

template <class FS>
struct EngineKernels {
    using Update = GhostUpdate<FS::kFriction>;

    /// Bytes of the sort's working space for d.total keys of `key_bits` bits (cub).
    static std::size_t sort_temp_bytes(const DeviceView& d, int key_bits, cudaStream_t stream);
    /// A neighbour rebuild: cell keys, the sort, every particle field moved into cell order,
    /// cell bounds, new rows (history carried by partner id), the rows' flip.
    static void rebuild(const DeviceView& d, std::size_t sort_temp_bytes, int key_bits,
                        cudaStream_t stream);
    /// First half kick and drift, the step's end; with `after_step` the previous step's second
    /// half kick fused in front. `use_handle`: the rebuild decision sets `handle`'s condition.
    static void kick_drift(const DeviceView& d, bool after_step, cudaGraphConditionalHandle handle,
                           int use_handle, cudaStream_t stream);
    /// Forces and torques with `lanes` lanes per particle (1, 4 or 8).
    static void forces(const DeviceView& d, int lanes, cudaStream_t stream);
    /// The second half kick.
    static void kick(const DeviceView& d, cudaStream_t stream);
    /// A stage check: the slots' observations, their stage decisions, and the baffle
    /// histories of the slots it opened.
    static void checks(const DeviceView& d, cudaStream_t stream);
    /// The baffle histories of one slot's particles dropped (its opening, host-driven).
    static void drop_baffle_histories(const DeviceView& d, int slot, cudaStream_t stream);
    /// out[k] = the ghost refresh of particle idx[k]; ghost idx[k] takes in[k].
    static void pack_ghosts(const DeviceView& d, const int32_t* idx, int64_t count, Update* out,
                            cudaStream_t stream);
    static void unpack_ghosts(const DeviceView& d, const int32_t* idx, int64_t count,
                              const Update* in, cudaStream_t stream);
};

}  // namespace hopper::cuda
