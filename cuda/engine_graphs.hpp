#pragma once
// The DeviceEngine's stepping: the rebuild and the chunks of steps captured as CUDA graphs.
#include "cuda/check_kernels.cuh"
#include "cuda/rebuild_kernels.cuh"
#include "cuda/step_kernels.cuh"

namespace hopper::cuda {

// ---- the rebuild, captured once --------------------------------------------------------------

/// Moves one per-particle field into the sorted order (through a scratch buffer, so the graph's
/// pointers stay fixed).
template <class FS>
template <class T>
void DeviceEngine<FS>::reorder(T* field) {
    const std::size_t n = static_cast<std::size_t>(m_total);
    T* scratch = reinterpret_cast<T*>(m_scratch.data());
    kernels::gather<<<blocks_for(m_total), kBlock, 0, m_stream>>>(field, scratch, m_idx_sorted.data(),
                                                                  m_total);
    HOPPER_CUDA_CHECK(cudaMemcpyAsync(field, scratch, n * sizeof(T), cudaMemcpyDeviceToDevice, m_stream));
}

template <class FS>
void DeviceEngine<FS>::launch_rebuild_kernels() {
    const DeviceView d = view();
    const int g = blocks_for(m_total);
    const std::size_t P = static_cast<std::size_t>(m_total);
    kernels::cell_keys<<<g, kBlock, 0, m_stream>>>(d);
    HOPPER_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(
        m_sort_temp.data(), m_sort_temp_bytes, m_key.data(), m_key_sorted.data(), m_idx.data(),
        m_idx_sorted.data(), static_cast<int>(m_total), 0, m_key_bits, m_stream));
    // the particles move into cell order (each slot stays in its own range); the old rows stay
    // where they were and are read through the old positions and old ids
    HOPPER_CUDA_CHECK(cudaMemcpyAsync(m_id_old.data(), m_id.data(), P * sizeof(int64_t),
                                      cudaMemcpyDeviceToDevice, m_stream));
    kernels::gather<<<g, kBlock, 0, m_stream>>>(m_id_old.data(), m_id.data(), m_idx_sorted.data(), m_total);
    for_each_field([&](const FieldInfo& f, auto& buffer) {
        if (!f.present(FS::kFriction)) return;
        for (int s = 0; s < f.width; ++s) reorder(buffer.data() + s * P);
    }, m_p);
    m_cell_start.fill_zero(m_cell_start.size(), 0, m_stream);
    m_cell_end.fill_zero(m_cell_end.size(), 0, m_stream);
    kernels::cell_bounds<<<g, kBlock, 0, m_stream>>>(d);
    kernels::build_rows<FS><<<g, kBlock, 0, m_stream>>>(d);
    kernels::finish_rebuild<<<1, 1, 0, m_stream>>>(d);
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
    const DeviceView d = view();
    kernels::observe<FS><<<blocks_for(m_total), kBlock, 0, m_stream>>>(d);
    kernels::stage_check<<<blocks_for(m_slots), kBlock, 0, m_stream>>>(d);
    if constexpr (FS::kFriction) kernels::drop_baffle_histories<FS><<<blocks_for(m_total), kBlock, 0, m_stream>>>(d, -1);
}

template <class FS>
void DeviceEngine<FS>::launch_forces(const DeviceView& d) {
    const int g = blocks_for(m_total * m_lanes);
    switch (m_lanes) {
        case 1: kernels::forces<FS, 1><<<g, kBlock, 0, m_stream>>>(d); break;
        case 4: kernels::forces<FS, 4><<<g, kBlock, 0, m_stream>>>(d); break;
        default: kernels::forces<FS, 8><<<g, kBlock, 0, m_stream>>>(d); break;
    }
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
    const int g = blocks_for(m_total);
    cudaGraph_t graph;
    HOPPER_CUDA_CHECK(cudaGraphCreate(&graph, 0));
    try {
        HOPPER_CUDA_CHECK(cudaStreamBeginCaptureToGraph(m_stream, graph, nullptr, nullptr, 0,
                                                        cudaStreamCaptureModeThreadLocal));
        for (int64_t s = 0; s < steps; ++s) {
            // the second half kick of step s-1 is fused into the first of step s
            cudaGraphConditionalHandle handle;
            HOPPER_CUDA_CHECK(cudaGraphConditionalHandleCreate(&handle, graph, 0, cudaGraphCondAssignDefault));
            if (s == 0) kernels::kick_drift<FS, false><<<g, kBlock, 0, m_stream>>>(d, handle, 1);
            else kernels::kick_drift<FS, true><<<g, kBlock, 0, m_stream>>>(d, handle, 1);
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
        kernels::kick<FS><<<g, kBlock, 0, m_stream>>>(d);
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
    const int g = blocks_for(m_total);
    for (int64_t s = 0; s < steps; ++s) {
        kernels::kick_drift<FS, false><<<g, kBlock, 0, m_stream>>>(d, cudaGraphConditionalHandle{}, 0);
        HOPPER_CUDA_LAUNCHED();
        Control k;
        m_control.download(&k, 1, 0, m_stream);
        synchronize();
        if (k.rebuild) rebuild_now();
        launch_forces(d);
        HOPPER_CUDA_LAUNCHED();
        kernels::kick<FS><<<g, kBlock, 0, m_stream>>>(d);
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
