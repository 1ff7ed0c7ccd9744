#pragma once
// The DeviceEngine's slots: a decomposition's half steps, host-driven slots loaded and stored,
// device-driven replicas started (host code; the kernels behind cuda/engine_kernels.hpp).
#include <algorithm>
#include <cstddef>
#include <string>

#include "core/bytes.hpp"
#include "core/error.hpp"
#include "cuda/device_view.hpp"
#include "cuda/engine_kernels.hpp"

namespace hopper::cuda {

// ---- decomposition ----------------------------------------------------------------------------

template <class FS>
FirstHalfStep DeviceEngine<FS>::first_half_step() {
    const DeviceView d = view();
    EngineKernels<FS>::kick_drift(d, false, cudaGraphConditionalHandle{}, 0, m_stream);
    HOPPER_CUDA_LAUNCHED();
    Control k;
    m_control.download(&k, 1, 0, m_stream);
    synchronize();
    const auto exits = static_cast<int64_t>(k.exits_total - m_exits_seen);
    m_exits_seen = k.exits_total;
    return {exits, bits_double(k.last_disp2_bits)};
}

template <class FS>
void DeviceEngine<FS>::second_half_step() {
    const DeviceView d = view();
    launch_forces(d);
    EngineKernels<FS>::kick(d, m_stream);
    HOPPER_CUDA_LAUNCHED();
}

template <class FS>
void DeviceEngine<FS>::pack_ghosts(const int32_t* idx, int64_t count, Update* out) {
    if (count == 0) return;
    EngineKernels<FS>::pack_ghosts(view(), idx, count, out, m_stream);
    HOPPER_CUDA_LAUNCHED();
}

template <class FS>
void DeviceEngine<FS>::unpack_ghosts(const int32_t* idx, int64_t count, const Update* in) {
    if (count == 0) return;
    EngineKernels<FS>::unpack_ghosts(view(), idx, count, in, m_stream);
    HOPPER_CUDA_LAUNCHED();
}

// ---- host-driven slots -------------------------------------------------------------------------

namespace {
/// Planes of n values (the slot layout, on the host) for every field a feature set with (or
/// without) rotation has: zeros, radius and mass 1, and the given state and exit flag.
ParticleFields<HostArray> blank_planes(int64_t n, bool rotation, uint8_t active, uint8_t exited) {
    ParticleFields<HostArray> planes;
    for_each_field([&](const FieldInfo& f, auto& v) {
        if (f.present(rotation)) v.assign(n * f.width, {});
    }, planes);
    std::fill(planes.radius.begin(), planes.radius.end(), Real(1));  // never a zero division
    std::fill(planes.mass.begin(), planes.mass.end(), Real(1));
    std::fill(planes.active.begin(), planes.active.end(), active);
    std::fill(planes.exited.begin(), planes.exited.end(), exited);
    return planes;
}

/// Store particle a's fields into position at of the planes (fields the store lacks stay).
void put_particle(const ParticleStore& p, std::size_t a, int64_t at, int64_t n,
                  ParticleFields<HostArray>& planes) {
    for_each_field([&](const FieldInfo& f, auto& to, const auto& from) {
        if (to.empty() || !f.present(p.rotation)) return;
        for (int s = 0; s < f.width; ++s) to[s * n + at] = from[a * f.width + s];
    }, planes, p);
}
}  // namespace

template <class FS>
void DeviceEngine<FS>::upload_fields(int slot, const ParticleFields<HostArray>& host) {
    const int64_t n = m_n, base = slot * n, P = m_total;
    for_each_field([&](const FieldInfo& f, auto& buffer, const auto& planes) {
        if (!f.present(FS::kFriction)) return;
        for (int s = 0; s < f.width; ++s) buffer.upload(&planes[s * n], n, s * P + base, m_stream);
    }, m_p, host);
    m_ref.upload(host.position.data(), n, base, m_stream);
    reset_ids(slot);  // uploaded in id order
}

template <class FS>
ParticleFields<HostArray> DeviceEngine<FS>::download_fields(int slot) {
    const int64_t n = m_n, base = slot * n, P = m_total;
    ParticleFields<HostArray> host;
    for_each_field([&](const FieldInfo& f, auto& buffer, auto& planes) {
        if (!f.present(FS::kFriction)) return;
        planes.resize(n * f.width);
        for (int s = 0; s < f.width; ++s) buffer.download(&planes[s * n], n, s * P + base, m_stream);
    }, m_p, host);
    synchronize();
    return host;
}

template <class FS>
void DeviceEngine<FS>::load_slot(int slot, const ParticleStore& p, const ContactRows& rows,
                                 const StepCounters& counters, bool baffle_closed, bool rebuild,
                                 const std::vector<uint8_t>* owned) {
    const int64_t n = m_n, base = slot * n, P = m_total;
    ParticleFields<HostArray> planes = blank_planes(n, FS::kFriction, kOut, 1);
    std::vector<int32_t> count(n, 0), partner(n * kMaxRow, 0);
    std::vector<Vec3> history(FS::kFriction ? n * kMaxRow : 0);
    for (std::size_t a = 0; a < p.size(); ++a) {
        const int64_t id = p.id[a];
        if (id < 0 || id >= n)
            throw RunError("particle id " + std::to_string(id) +
                           " is outside the GPU slot's capacity " + std::to_string(n));
        put_particle(p, a, id, n, planes);
        planes.active[id] = !p.active[a] ? kOut
                            : p.active[a] == kFixedParticle ? kFixed
                            : owned && !(*owned)[a] ? kGhost : kActive;
        const int64_t len = rows.rows() > a ? rows.row_start[a + 1] - rows.row_start[a] : 0;
        if (len > kMaxRow)
            throw RunError("particle " + std::to_string(id) + " has " + std::to_string(len) +
                           " listed neighbours, more than the GPU row capacity " +
                           std::to_string(kMaxRow) + "; reduce neighbor_skin");
        count[id] = static_cast<int32_t>(len);
        for (int64_t e = 0; e < len; ++e) {
            const int64_t k = rows.row_start[a] + e;
            partner[e * n + id] = static_cast<int32_t>(base + rows.partner_id[k]);
            if constexpr (FS::kFriction)
                if (!rows.history.empty()) history[e * n + id] = rows.history[k];
        }
    }
    Control k;
    m_control.download(&k, 1, 0, m_stream);
    synchronize();
    const int cur = k.parity;
    upload_fields(slot, planes);
    m_count[cur].upload(count.data(), n, base, m_stream);
    m_count[1 - cur].fill_zero(n, base, m_stream);
    for (int e = 0; e < kMaxRow; ++e) {
        m_partner[cur].upload(&partner[e * n], n, e * P + base, m_stream);
        if constexpr (FS::kFriction) m_history[cur].upload(&history[e * n], n, e * P + base, m_stream);
    }
    SlotStatus st;
    st.stage.counters = counters;
    st.stage.baffle_closed = baffle_closed;
    st.stage.inserted = n;
    st.running = 1;
    st.device_stages = 0;
    m_status.upload(&st, 1, slot, m_stream);
    const SlotAccum empty = empty_accum();
    m_accum.upload(&empty, 1, slot, m_stream);
    if (rebuild) rebuild_now();
    synchronize();  // the host vectors above go out of scope
    check_flags();
}

template <class FS>
void DeviceEngine<FS>::store_slot(int slot, ParticleStore& p, ContactRows& rows,
                                  bool keep_ghost_partners) {
    const int64_t n = m_n, base = slot * n, P = m_total;
    std::vector<int32_t> count(n), partner(n * kMaxRow);
    std::vector<Vec3> history(FS::kFriction ? n * kMaxRow : 0);
    std::vector<int64_t> id_at(n);
    Control k;
    m_control.download(&k, 1, 0, m_stream);
    synchronize();
    const int cur = k.parity;
    m_id.download(id_at.data(), n, base, m_stream);
    m_count[cur].download(count.data(), n, base, m_stream);
    for (int e = 0; e < kMaxRow; ++e) {
        m_partner[cur].download(&partner[e * n], n, e * P + base, m_stream);
        if constexpr (FS::kFriction) m_history[cur].download(&history[e * n], n, e * P + base, m_stream);
    }
    const ParticleFields<HostArray> planes = download_fields(slot);  // waits
    const std::vector<uint8_t>& state = planes.active;

    p = ParticleStore{};
    p.rotation = FS::kFriction;
    rows.clear();
    // the slot is in cell order: position k holds particle id_at[k]; the store is in id order
    std::vector<int64_t> at(n);
    for (int64_t k = 0; k < n; ++k) at[id_at[k]] = k;
    // the particles still in the simulation: kActive and kFixed (the store's kMovingParticle
    // and kFixedParticle)
    auto kept = [&](int64_t q) { return state[q] == kActive || state[q] == kFixed; };
    std::vector<int32_t> index_of(n, -1);
    for (int64_t id = 0; id < n; ++id) {
        const int64_t q = at[id];
        if (!kept(q)) continue;
        index_of[id] = static_cast<int32_t>(p.size());
        p.id.push_back(id);
        for_each_field([&](const FieldInfo& f, auto& to, const auto& from) {
            if (!f.present(FS::kFriction)) return;
            for (int s = 0; s < f.width; ++s) to.push_back(from[s * n + q]);
        }, p, planes);
    }
    for (int64_t id = 0; id < n; ++id) {
        const int64_t q = at[id];
        if (!kept(q)) continue;
        for (int e = 0; e < count[q]; ++e) {
            const int64_t pq = partner[e * n + q] - base;
            const int64_t pid = id_at[pq];
            const bool ghost = keep_ghost_partners && state[pq] == kGhost;
            if (index_of[pid] < 0 && !ghost) continue;  // partner gone: its history was zero anyway
            rows.partner.push_back(index_of[pid]);
            rows.partner_id.push_back(pid);
            if constexpr (FS::kFriction) rows.history.push_back(history[e * n + q]);
        }
        rows.row_start.push_back(static_cast<int64_t>(rows.partner.size()));
    }
}

template <class FS>
void DeviceEngine<FS>::set_baffle(int slot, bool closed) {
    patch_status(slot, offsetof(SlotStatus, stage) + offsetof(StageState, baffle_closed), closed);
    if (!closed && FS::kFriction) {
        EngineKernels<FS>::drop_baffle_histories(view(), slot, m_stream);
        HOPPER_CUDA_LAUNCHED();
        synchronize();
    }
}

template <class FS>
StepCounters DeviceEngine<FS>::counters(int slot) {
    SlotStatus st;
    m_status.download(&st, 1, slot, m_stream);
    synchronize();
    check_flags();
    return st.stage.counters;
}

template <class FS>
void DeviceEngine<FS>::set_counters(int slot, const StepCounters& counters) {
    patch_status(slot, offsetof(SlotStatus, stage) + offsetof(StageState, counters), counters);
}

template <class FS>
Observation DeviceEngine<FS>::observe(int slot) {
    launch_check_kernels();
    HOPPER_CUDA_LAUNCHED();
    SlotStatus st;
    m_status.download(&st, 1, slot, m_stream);
    synchronize();
    return st.last;
}

// ---- device-driven slots -----------------------------------------------------------------------

template <class FS>
void DeviceEngine<FS>::start_replica(int slot, const PourPlan& plan) {
    const ParticleStore& p = plan.particles;
    const int64_t n = m_n, base = slot * n;
    if (static_cast<int64_t>(p.size()) != n)
        throw RunError("a pour plan of " + std::to_string(p.size()) +
                       " particles does not fit a slot of " + std::to_string(n));
    ParticleFields<HostArray> planes = blank_planes(n, FS::kFriction, kOut, 0);
    for (int64_t i = 0; i < n; ++i) {
        put_particle(p, i, i, n, planes);  // a plan's particle i is particle id i
        planes.active[i] = p.active[i] == kFixedParticle ? kFixed : i < plan.layer_end[0] ? kActive : kPending;
    }
    std::vector<int64_t> layer_end(n, n);
    std::copy(plan.layer_end.begin(), plan.layer_end.end(), layer_end.begin());
    upload_fields(slot, planes);
    for (int b = 0; b < 2; ++b) m_count[b].fill_zero(n, base, m_stream);
    m_layer_end.upload(layer_end.data(), n, base, m_stream);
    SlotStatus st;
    st.stage.inserted = plan.layer_end[0];
    st.layers = plan.layers();
    st.layers_in = 1;
    st.running = 1;
    st.device_stages = 1;
    m_status.upload(&st, 1, slot, m_stream);
    const SlotAccum empty = empty_accum();
    m_accum.upload(&empty, 1, slot, m_stream);
    const int one = 1;
    HOPPER_CUDA_CHECK(cudaMemcpyAsync(&m_control.data()->force_rebuild, &one, sizeof one,
                                      cudaMemcpyHostToDevice, m_stream));
    synchronize();  // the host vectors above go out of scope
}

template <class FS>
void DeviceEngine<FS>::continue_replica(int slot, const SimState& state, const StageState& stage,
                                        int64_t layers) {
    load_slot(slot, state.particles, state.rows, stage.counters, stage.baffle_closed);
    SlotStatus st;
    st.stage = stage;
    st.layers = st.layers_in = layers;
    st.running = 1;
    st.device_stages = 1;
    m_status.upload(&st, 1, slot, m_stream);
    synchronize();
}

template <class FS>
void DeviceEngine<FS>::read_status(std::vector<SlotStatus>& out) {
    out.resize(m_slots);
    m_status.download(out.data(), out.size(), 0, m_stream);
    synchronize();
    check_flags();
}

}  // namespace hopper::cuda
