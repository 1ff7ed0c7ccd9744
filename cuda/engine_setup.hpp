#pragma once
// The DeviceEngine's buffers, its view for the kernels and its per-slot settings (host code).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <string>

#include "core/error.hpp"
#include "cuda/device_view.hpp"
#include "cuda/engine_kernels.hpp"

namespace hopper::cuda {

namespace {
/// Lanes per particle in the force kernel: a small pool has too few particles to hide the
/// latency of its loads, so it spreads each row over several lanes; a large one is bound by
/// bytes and takes one lane per particle. HOPPER_CUDA_LANES (1, 4 or 8) overrides (benchmarks).
int lanes_per_particle(int64_t particles) {
    if (const char* env = std::getenv("HOPPER_CUDA_LANES")) {
        const std::string v = env;
        if (v == "1" || v == "4" || v == "8") return std::stoi(v);
        throw RunError("HOPPER_CUDA_LANES must be 1, 4 or 8, not '" + v + "'");
    }
    // measured on an H100 (bench/results/cuda.md): 8 lanes win at 5,000 particles, 1 lane at
    // 40,000; spread the lanes while they stay within about 100,000 threads
    for (const int lanes : {8, 4})
        if (lanes * particles <= 100000) return lanes;
    return 1;
}
}  // namespace

template <class FS>
DeviceEngine<FS>::DeviceEngine(const SimParams& shared, int slots, int64_t check_every)
    : m_shared(shared), m_slots(slots), m_n(shared.capacity), m_total(slots * shared.capacity),
      m_check_every(check_every) {
    if (slots < 1 || m_n < 1) throw RunError("the CUDA backend needs at least one slot and particle");
    if (m_total >= (int64_t(1) << 31))
        throw RunError("the replica pool holds more than 2^31 particles; use fewer slots");
    const char* graphs = std::getenv("HOPPER_CUDA_GRAPHS");
    m_use_graphs = !(graphs && std::string(graphs) == "0");
    m_lanes = lanes_per_particle(m_total);
    HOPPER_CUDA_CHECK(cudaStreamCreateWithFlags(&m_stream, cudaStreamNonBlocking));

    // one cell grid per slot over the funnel; cells no smaller than the neighbour cutoff
    const Real cell = 2 * shared.max_radius + shared.skin;
    const Real half = shared.funnel.cylinder_radius + cell;
    m_grid.origin = {-half, -half, shared.grid_bottom};
    m_grid.inv_cell = 1 / cell;
    m_grid.nx = m_grid.ny = static_cast<int>(std::ceil(2 * half / cell)) + 1;
    m_grid.nz = static_cast<int>(std::ceil((shared.grid_top - shared.grid_bottom) / cell)) + 1;
    // plus one parking cell per slot for the particles out of the simulation
    const uint64_t cells = uint64_t(m_grid.nx) * m_grid.ny * m_grid.nz + 1;
    const uint64_t keys = cells * uint64_t(slots);
    if (keys >= kNoCell) throw RunError("the replica pool's cell grid needs more than 2^32 cells");
    m_grid.cells_per_slot = static_cast<uint32_t>(cells);
    m_key_bits = 1;
    while ((uint64_t(1) << m_key_bits) < keys) ++m_key_bits;

    const std::size_t P = static_cast<std::size_t>(m_total);
    for_each_field([&](const FieldInfo& f, auto& buffer) {
        if (f.present(FS::kFriction)) buffer.resize(P * f.width);
    }, m_p);
    m_p.active.fill_zero(P, 0, m_stream);  // kOut
    m_ref.resize(P);
    for (int b = 0; b < 2; ++b) {
        m_partner[b].resize(P * kMaxRow);
        m_count[b].resize(P);
        m_count[b].fill_zero(P, 0, m_stream);
        if constexpr (FS::kFriction) m_history[b].resize(P * kMaxRow);
    }
    m_key.resize(P);
    m_key_sorted.resize(P);
    m_idx.resize(P);
    m_idx_sorted.resize(P);
    m_id.resize(P);
    m_id_old.resize(P);
    m_scratch.resize(P * kLargestField);
    m_id_order.resize(static_cast<std::size_t>(m_n));
    std::iota(m_id_order.begin(), m_id_order.end(), int64_t(0));
    for (int s = 0; s < slots; ++s) reset_ids(s);
    m_cell_start.resize(keys);
    m_cell_end.resize(keys);
    m_sort_temp_bytes = EngineKernels<FS>::sort_temp_bytes(view(), m_key_bits, m_stream);
    m_sort_temp.resize(std::max<std::size_t>(m_sort_temp_bytes, 1));
    m_config.resize(slots);
    m_status.resize(slots);
    m_accum.resize(slots);
    m_control.resize(1);
    m_layer_end.resize(P);
    std::vector<SlotStatus> idle(slots);
    m_status.upload(idle.data(), idle.size(), 0, m_stream);
    std::vector<SlotAccum> empty(slots, empty_accum());
    m_accum.upload(empty.data(), empty.size(), 0, m_stream);
    m_control.fill_zero(1, 0, m_stream);
    SlotConfig base;
    base.funnel = shared.funnel;
    base.exit_z = shared.exit_z;
    base.removal_z = shared.removal_z;
    base.observe_radius = shared.observe_radius;
    base.rules.energy_unit = shared.energy_unit;
    for (int s = 0; s < slots; ++s) set_config(s, base);
    // the kernels only ever read sorted lists that a rebuild wrote: start from an empty one
    rebuild_now();
    synchronize();
}

template <class FS>
DeviceEngine<FS>::~DeviceEngine() {
    for (auto& [key, exec] : m_chunks) cudaGraphExecDestroy(exec);
    if (m_rebuild_exec) cudaGraphExecDestroy(m_rebuild_exec);
    if (m_rebuild_graph) cudaGraphDestroy(m_rebuild_graph);
    if (m_stream) cudaStreamDestroy(m_stream);
}

template <class FS>
DeviceView DeviceEngine<FS>::view() {
    DeviceView d{};
    for_each_field([](const FieldInfo&, auto*& to, auto& buffer) { to = buffer.data(); },
                   static_cast<ParticleFields<DevicePtr>&>(d), m_p);
#define HOPPER_VIEW_OF_BUFFER(T, name, copies, role) point_at(d.name, m_##name);
    HOPPER_ENGINE_BUFFERS(HOPPER_VIEW_OF_BUFFER)
#undef HOPPER_VIEW_OF_BUFFER
    d.n = m_n;
    d.total = m_total;
    d.slots = m_slots;
    d.grid = m_grid;
    d.fp = force_params(m_shared);
    d.skin = m_shared.skin;
    return d;
}

template <class FS>
void DeviceEngine<FS>::reset_ids(int slot) {
    m_id.upload(m_id_order.data(), m_id_order.size(), static_cast<std::size_t>(slot * m_n), m_stream);
}

template <class FS>
void DeviceEngine<FS>::set_config(int slot, const SlotConfig& config) {
    m_config.upload(&config, 1, slot, m_stream);
}

template <class FS>
template <class T>
void DeviceEngine<FS>::patch_status(int slot, std::size_t offset, const T& value) {
    auto* base = reinterpret_cast<unsigned char*>(m_status.data() + slot) + offset;
    HOPPER_CUDA_CHECK(cudaMemcpyAsync(base, &value, sizeof(T), cudaMemcpyHostToDevice, m_stream));
    synchronize();  // `value` lives on the caller's stack
}

}  // namespace hopper::cuda
