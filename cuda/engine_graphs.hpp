#pragma once
// The DeviceEngine's stepping: the rebuild and the chunks of steps captured as CUDA graphs
// (host code; the kernels behind cuda/engine_kernels.hpp).
#include <algorithm>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "cuda/device_view.hpp"
#include "cuda/engine_kernels.hpp"

namespace hopper::cuda {

namespace {
constexpr int64_t kMaxChunk = 250;  ///< steps captured in one graph at most
}  // namespace

// ---- the rebuild, captured once --------------------------------------------------------------

template <class FS>
void DeviceEngine<FS>::launch_rebuild_kernels() {
    EngineKernels<FS>::rebuild(view(), m_sort_temp_bytes, m_key_bits, m_stream);
}

/// Ends a failed capture and clears its error, so the engine can go on without graphs.
template <class FS>
void DeviceEngine<FS>::abandon_capture(const std::exception& e) {
    cudaGraph_t partial = nullptr;
    cudaStreamEndCapture(m_stream, &partial);
    if (partial) cudaGraphDestroy(partial);
    cudaGetLastError();
    std::fprintf(stderr, "warning: CUDA graph capture failed (%s); stepping without graphs\n",
                 e.what());
    m_use_graphs = false;
}

template <class FS>
void DeviceEngine<FS>::capture_rebuild() {
    try {
        HOPPER_CUDA_CHECK(cudaStreamBeginCapture(m_stream, cudaStreamCaptureModeThreadLocal));
        launch_rebuild_kernels();
        HOPPER_CUDA_CHECK(cudaStreamEndCapture(m_stream, &m_rebuild_graph));
        HOPPER_CUDA_CHECK(cudaGraphInstantiate(&m_rebuild_exec, m_rebuild_graph, 0));
    } catch (const RunError& e) {
        abandon_capture(e);
        m_rebuild_graph = nullptr;
        m_rebuild_exec = nullptr;
    }
}

template <class FS>
void DeviceEngine<FS>::rebuild_now() {
    if (m_use_graphs && !m_rebuild_exec) capture_rebuild();
    if (m_rebuild_exec) HOPPER_CUDA_CHECK(cudaGraphLaunch(m_rebuild_exec, m_stream));
    else launch_rebuild_kernels();
    HOPPER_CUDA_LAUNCHED();
}

// ---- stepping --------------------------------------------------------------------------------

template <class FS>
void DeviceEngine<FS>::launch_check_kernels() {
    EngineKernels<FS>::checks(view(), m_stream);
}

template <class FS>
void DeviceEngine<FS>::launch_forces(const DeviceView& d) {
    EngineKernels<FS>::forces(d, m_lanes, m_stream);
}

/// One graph: `steps` steps, each with its rebuild as a conditional node, then (with
/// `checks`) the check kernels. Cached by length.
template <class FS>
cudaGraphExec_t DeviceEngine<FS>::chunk_graph(int64_t steps, bool checks) {
    const auto key = std::make_pair(steps, checks);
    if (auto it = m_chunks.find(key); it != m_chunks.end()) return it->second;
    if (!m_rebuild_graph) capture_rebuild();
    if (!m_rebuild_graph) return nullptr;
    const DeviceView d = view();
    cudaGraph_t graph;
    HOPPER_CUDA_CHECK(cudaGraphCreate(&graph, 0));
    try {
        HOPPER_CUDA_CHECK(cudaStreamBeginCaptureToGraph(m_stream, graph, nullptr, nullptr, 0,
                                                        cudaStreamCaptureModeThreadLocal));
        for (int64_t s = 0; s < steps; ++s) {
            // the second half kick of step s-1 is fused into the first of step s
            cudaGraphConditionalHandle handle;
            HOPPER_CUDA_CHECK(cudaGraphConditionalHandleCreate(&handle, graph, 0, cudaGraphCondAssignDefault));
            EngineKernels<FS>::kick_drift(d, s != 0, handle, 1, m_stream);
            // the rebuild, run only when the step's end set the condition
            cudaStreamCaptureStatus status;
            const cudaGraphNode_t* deps = nullptr;
            std::size_t ndeps = 0;
            HOPPER_CUDA_CHECK(cudaStreamGetCaptureInfo(m_stream, &status, nullptr, nullptr, &deps,
                                                       nullptr, &ndeps));
            cudaGraphNodeParams params{};
            params.type = cudaGraphNodeTypeConditional;
            params.conditional.handle = handle;
            params.conditional.type = cudaGraphCondTypeIf;
            params.conditional.size = 1;
            cudaGraphNode_t cond;
            HOPPER_CUDA_CHECK(cudaGraphAddNode(&cond, graph, deps, nullptr, ndeps, &params));
            cudaGraphNode_t body;
            HOPPER_CUDA_CHECK(cudaGraphAddChildGraphNode(&body, params.conditional.phGraph_out[0],
                                                         nullptr, 0, m_rebuild_graph));
            HOPPER_CUDA_CHECK(cudaStreamUpdateCaptureDependencies(m_stream, &cond, nullptr, 1,
                                                                  cudaStreamSetCaptureDependencies));
            launch_forces(d);
        }
        EngineKernels<FS>::kick(d, m_stream);
        if (checks) launch_check_kernels();
        HOPPER_CUDA_CHECK(cudaStreamEndCapture(m_stream, &graph));
        HOPPER_CUDA_LAUNCHED();
        cudaGraphExec_t exec;
        HOPPER_CUDA_CHECK(cudaGraphInstantiate(&exec, graph, 0));
        HOPPER_CUDA_CHECK(cudaGraphDestroy(graph));
        m_chunks[key] = exec;
        return exec;
    } catch (const RunError& e) {
        abandon_capture(e);
        return nullptr;
    }
}

/// Without graphs (HOPPER_CUDA_GRAPHS=0, for debugging tools): the same kernels, the rebuild
/// decision read back every step.
template <class FS>
void DeviceEngine<FS>::run_direct(int64_t steps, bool checks) {
    const DeviceView d = view();
    for (int64_t s = 0; s < steps; ++s) {
        EngineKernels<FS>::kick_drift(d, false, cudaGraphConditionalHandle{}, 0, m_stream);
        HOPPER_CUDA_LAUNCHED();
        Control k;
        m_control.download(&k, 1, 0, m_stream);
        synchronize();
        if (k.rebuild) rebuild_now();
        launch_forces(d);
        HOPPER_CUDA_LAUNCHED();
        EngineKernels<FS>::kick(d, m_stream);
        HOPPER_CUDA_LAUNCHED();
    }
    if (checks) {
        launch_check_kernels();
        HOPPER_CUDA_LAUNCHED();
    }
}

template <class FS>
void DeviceEngine<FS>::advance(int64_t steps, bool device_checks) {
    if (device_checks && steps % m_check_every != 0)
        throw RunError("device-driven slots advance by whole check intervals");
    while (steps > 0) {
        const int64_t chunk = device_checks ? m_check_every : std::min(steps, kMaxChunk);
        const cudaGraphExec_t graph = m_use_graphs ? chunk_graph(chunk, device_checks) : nullptr;
        if (graph) HOPPER_CUDA_CHECK(cudaGraphLaunch(graph, m_stream));
        else run_direct(chunk, device_checks);
        steps -= chunk;
    }
}

template <class FS>
void DeviceEngine<FS>::synchronize() {
    HOPPER_CUDA_CHECK(cudaStreamSynchronize(m_stream));
}

template <class FS>
void DeviceEngine<FS>::check_flags() {
    Control k;
    m_control.download(&k, 1, 0, m_stream);
    synchronize();
    if (k.overflow)
        throw RunError("a particle has more than " + std::to_string(kMaxRow) +
                       " neighbours within r_i + r_j + neighbor_skin on the GPU; reduce the "
                       "scene's neighbor_skin");
}

}  // namespace hopper::cuda
