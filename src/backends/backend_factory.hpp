#pragma once
#include <cstddef>
#include <memory>
#include <string>

#include "decomposition/decomposed_backend.hpp"
#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "scene/scene.hpp"
#include "sim/backend.hpp"
#include "sim/replica_pool.hpp"

namespace hopper {

enum class BackendKind { Cpu, Cuda };

/// "cpu" or "cuda"; anything else is a RunError naming the choices.
BackendKind parse_backend(const std::string& name);
const char* backend_name(BackendKind kind);

/// Was this build compiled with the CUDA backend?
bool cuda_compiled();
/// GPUs the CUDA runtime sees (0 without the CUDA backend or without a device).
int cuda_device_count();
/// Name of the GPU the CUDA backend runs on ("" when there is none).
std::string cuda_device_name();

/// Device-to-device copy bandwidth of that GPU, bytes read plus written per second (0 without).
double cuda_copy_bandwidth();

/// Bytes of that GPU's memory in use by every process, and its total (both 0 without).
struct DeviceMemory {
    std::size_t used = 0, total = 0;
};
DeviceMemory cuda_device_memory();

/// A single-replica backend (the stage machine runs on the host, ReplicaRun).
std::unique_ptr<Backend> make_backend(BackendKind kind, const Features& features,
                                      const SimParams& params);
/// A replica pool of `slots` replicas at a time, for jobs of scenes that share the base
/// scene's features, time step, materials and particle count.
std::unique_ptr<ReplicaPool> make_replica_pool(BackendKind kind, const SceneDesc& base, int slots);

/// One rank's backend of a domain decomposition (decomposition/decomposed_backend.hpp), on the CPU or on
/// this rank's GPU.
std::unique_ptr<DecomposedBackend> make_decomposed_backend(BackendKind kind, const Features& features,
                                                           const SimParams& params, const Comm& comm,
                                                           const OwnershipMap& map, int rebalance_every);

/// One GPU per rank: rank r of a node (OMPI_COMM_WORLD_LOCAL_RANK, else `rank`) takes GPU
/// r mod (GPUs visible); ranks beyond the GPU count share them. Without CUDA: nothing.
void select_gpu_of_rank(int rank);

/// The CPU pool: each replica through ReplicaRun with the CPU backend, one after another.
std::unique_ptr<ReplicaPool> make_cpu_replica_pool(const SceneDesc& base, int slots);

#ifdef HOPPER_WITH_CUDA
// defined in cuda/ (built only with the CUDA backend)
std::unique_ptr<Backend> make_cuda_backend(const Features& features, const SimParams& params);
std::unique_ptr<ReplicaPool> make_cuda_replica_pool(const SceneDesc& base, int slots);
std::unique_ptr<DecomposedBackend> make_decomposed_cuda_backend(const Features& features,
                                                                const SimParams& params,
                                                                const Comm& comm,
                                                                const OwnershipMap& map,
                                                                int rebalance_every);
void cuda_runtime_set_device(int device);
int cuda_runtime_device_count();
std::string cuda_runtime_device_name();
double cuda_runtime_copy_bandwidth();
DeviceMemory cuda_runtime_device_memory();
#endif

}  // namespace hopper
