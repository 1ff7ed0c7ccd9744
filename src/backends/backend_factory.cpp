#include "backends/backend_factory.hpp"

#include <cstdlib>
#include <string>

#include "core/error.hpp"

namespace hopper {

BackendKind parse_backend(const std::string& name) {
    if (name == "cpu") return BackendKind::Cpu;
    if (name == "cuda") {
        if (!cuda_compiled())
            throw RunError("--backend cuda: this build has no CUDA backend; configure with "
                           "-DHOPPER_ENABLE_CUDA=ON on a machine with the CUDA toolkit");
        return BackendKind::Cuda;
    }
    throw RunError("unknown backend '" + name + "'; choose cpu or cuda");
}

const char* backend_name(BackendKind kind) { return kind == BackendKind::Cuda ? "cuda" : "cpu"; }

#ifdef HOPPER_WITH_CUDA
bool cuda_compiled() { return true; }
int cuda_device_count() { return cuda_runtime_device_count(); }
std::string cuda_device_name() { return cuda_runtime_device_name(); }
double cuda_copy_bandwidth() { return cuda_runtime_copy_bandwidth(); }
DeviceMemory cuda_device_memory() { return cuda_runtime_device_memory(); }
#else
bool cuda_compiled() { return false; }
int cuda_device_count() { return 0; }
std::string cuda_device_name() { return ""; }
double cuda_copy_bandwidth() { return 0; }
DeviceMemory cuda_device_memory() { return {}; }
#endif

std::unique_ptr<Backend> make_backend(BackendKind kind, const Features& features,
                                      const SimParams& params) {
#ifdef HOPPER_WITH_CUDA
    if (kind == BackendKind::Cuda) return make_cuda_backend(features, params);
#endif
    if (kind == BackendKind::Cuda) parse_backend("cuda");  // throws: not compiled in
    return make_cpu_backend(features, params);
}

std::unique_ptr<ReplicaPool> make_replica_pool(BackendKind kind, const SceneDesc& base, int slots) {
    if (slots < 1) throw RunError("a replica pool needs at least one slot");
#ifdef HOPPER_WITH_CUDA
    if (kind == BackendKind::Cuda) return make_cuda_replica_pool(base, slots);
#endif
    if (kind == BackendKind::Cuda) parse_backend("cuda");
    return make_cpu_replica_pool(base, slots);
}

std::unique_ptr<DecomposedBackend> make_decomposed_backend(BackendKind kind, const Features& features,
                                                           const SimParams& params, const Comm& comm,
                                                           const OwnershipMap& map, int rebalance_every) {
#ifdef HOPPER_WITH_CUDA
    if (kind == BackendKind::Cuda)
        return make_decomposed_cuda_backend(features, params, comm, map, rebalance_every);
#endif
    if (kind == BackendKind::Cuda) parse_backend("cuda");
    return make_decomposed_cpu_backend(features, params, comm, map, rebalance_every);
}

void select_gpu_of_rank([[maybe_unused]] int rank) {
#ifdef HOPPER_WITH_CUDA  // without CUDA there is no GPU to pick
    const int gpus = cuda_device_count();
    if (gpus == 0) return;
    if (const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_RANK")) rank = std::atoi(local);
    cuda_runtime_set_device(rank % gpus);
#endif
}

}  // namespace hopper
