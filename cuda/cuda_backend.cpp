#include <algorithm>
#include <memory>
#include <vector>

#include "backends/backend_factory.hpp"
#include "cuda/device_engine.hpp"

namespace hopper {

namespace {

/// The Backend interface on the GPU: one host-driven slot of a DeviceEngine (the stage
/// machine runs on the host, in ReplicaRun). Used by `hopper run` for a single replica, by
/// checkpoints and snapshots, and by the backend tests shared with the CPU.
template <class FS>
class CudaBackend final : public Backend {
public:
    explicit CudaBackend(const SimParams& params) : m_params(params) {}

    std::string name() const override { return "cuda"; }

    void load(const SimState& state) override {
        int64_t needed = m_params.capacity;
        for (int64_t id : state.particles.id) needed = std::max(needed, id + 1);
        if (!m_engine || needed > m_engine->capacity()) {
            SimParams p = m_params;
            p.capacity = needed;
            m_engine = std::make_unique<cuda::DeviceEngine<FS>>(p, 1, 1);
        }
        m_engine->load_slot(0, state.particles, state.rows, m_counters, m_baffle_closed);
    }

    void store(SimState& state) const override {
        if (!m_engine) {
            state = SimState{};
            return;
        }
        m_engine->store_slot(0, state.particles, state.rows);
    }

    void set_baffle(bool closed) override {
        m_baffle_closed = closed;
        if (m_engine) m_engine->set_baffle(0, closed);
    }

    void advance(int64_t steps, StepCounters& c) override {
        m_engine->set_counters(0, c);
        m_engine->advance(steps, false);
        c = m_counters = m_engine->counters(0);
    }

    Observation observe() const override { return m_engine->observe(0); }

private:
    SimParams m_params;
    std::unique_ptr<cuda::DeviceEngine<FS>> m_engine;
    StepCounters m_counters;
    bool m_baffle_closed = true;
};

}  // namespace

std::unique_ptr<Backend> make_cuda_backend(const Features& features, const SimParams& params) {
    return dispatch_features(features, [&](auto fs) -> std::unique_ptr<Backend> {
        return std::make_unique<CudaBackend<decltype(fs)>>(params);
    });
}

void cuda_runtime_set_device(int device) { HOPPER_CUDA_CHECK(cudaSetDevice(device)); }

int cuda_runtime_device_count() {
    int n = 0;
    if (cudaGetDeviceCount(&n) != cudaSuccess) {
        cudaGetLastError();  // clear the sticky "no device" error
        return 0;
    }
    return n;
}

double cuda_runtime_copy_bandwidth() {
    // a device-to-device copy of 1 GiB, bytes read plus written, median of 9 repeats
    const std::size_t bytes = std::size_t(1) << 30;
    cuda::DeviceBuffer<unsigned char> a(bytes), b(bytes);
    HOPPER_CUDA_CHECK(cudaMemset(a.data(), 1, bytes));
    cudaEvent_t start, stop;
    HOPPER_CUDA_CHECK(cudaEventCreate(&start));
    HOPPER_CUDA_CHECK(cudaEventCreate(&stop));
    std::vector<float> ms;
    for (int k = 0; k < 10; ++k) {
        HOPPER_CUDA_CHECK(cudaEventRecord(start));
        HOPPER_CUDA_CHECK(cudaMemcpy(b.data(), a.data(), bytes, cudaMemcpyDeviceToDevice));
        HOPPER_CUDA_CHECK(cudaEventRecord(stop));
        HOPPER_CUDA_CHECK(cudaEventSynchronize(stop));
        float t = 0;
        HOPPER_CUDA_CHECK(cudaEventElapsedTime(&t, start, stop));
        if (k > 0) ms.push_back(t);  // the first is a warm-up
    }
    cudaEventDestroy(start);
    cudaEventDestroy(stop);
    std::sort(ms.begin(), ms.end());
    return 2.0 * bytes / (ms[ms.size() / 2] * 1e-3);
}

DeviceMemory cuda_runtime_device_memory() {
    std::size_t free = 0, total = 0;
    HOPPER_CUDA_CHECK(cudaMemGetInfo(&free, &total));
    return {total - free, total};
}

std::string cuda_runtime_device_name() {
    if (cuda_runtime_device_count() == 0) return "";
    int device = 0;
    HOPPER_CUDA_CHECK(cudaGetDevice(&device));
    cudaDeviceProp prop{};
    HOPPER_CUDA_CHECK(cudaGetDeviceProperties(&prop, device));
    return prop.name;
}

}  // namespace hopper
