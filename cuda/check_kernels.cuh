#pragma once
// The kernels of a stage check (observation, stage decision) and of the baffle's opening.
#include "cuda/device_view.cuh"

namespace hopper::cuda {

namespace kernels {

/// Each active particle's part of its slot's Observation (integer sums and maxima: the
/// result does not depend on the order of the atomics).
template <class FS, class V>
__global__ void observe(V d) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (i >= d.total || d.active[i] != kActive) return;
    const int64_t slot = i / d.n;
    if (!d.status[slot].running) return;
    const SlotConfig& c = d.config[slot];
    const Vec3 w = FS::kFriction ? d.omega[i] : Vec3{};
    const ParticleObservation o = observe_particle(c.funnel, d.position[i], d.velocity[i], w, d.radius[i],
                                                   d.mass[i], c.rules.energy_unit, c.observe_radius, d.fp.gravity);
    SlotAccum& a = d.accum[slot];
    atomicAdd(&a.active, 1ull);
    if (!d.exited[i]) atomicAdd(&a.in_funnel, 1ull);
    if (o.nonfinite) {
        atomicAdd(&a.nonfinite, 1ull);
        return;
    }
    if (o.kinetic_energy) atomicAdd(&a.energy, static_cast<unsigned long long>(o.kinetic_energy));
    if (o.potential_energy) atomicAdd(&a.potential, static_cast<unsigned long long>(o.potential_energy));
    if (o.escaped) atomicAdd(&a.escaped, 1ull);
    atomicMax(&a.speed_bits, double_bits(o.speed));
    {
        const ParticleView p = view_of(d);
        const int cur = d.control->parity;
        const RowView row{d.partner[cur], nullptr, i, d.total, d.count[cur][i]};
        const Real deepest = max_overlap_ratio<FS>(c.funnel, d.status[slot].stage.baffle_closed, p, i, row);
        if (deepest > 0) atomicMax(&a.overlap_bits, double_bits(deepest));
    }
    if (o.speed_near_orifice > 0) atomicMax(&a.near_bits, double_bits(o.speed_near_orifice));
    atomicMax(&a.height_key, ordered_key(o.height));
}

/// One check per slot: the totals become the slot's latest Observation; device-driven slots
/// then take their stage decision (stage_update, the function the CPU stage machine calls),
/// let the next pour batch in and stop when the replica has ended.
template <class V>
__global__ void stage_check(V d) {
    const int s = blockIdx.x * blockDim.x + threadIdx.x;
    if (s >= d.slots) return;
    SlotStatus& st = d.status[s];
    SlotAccum& a = d.accum[s];
    const unsigned long long exits_step = a.exits_step;
    if (st.running) st.last = observation_of(a);
    a = empty_accum();
    a.exits_step = exits_step;
    if (!st.running || !st.device_stages) return;
    const StageDecision dec =
        stage_update(d.config[s].rules, st.stage, st.last, st.layers - st.layers_in);
    if (dec.insert_layer) {
        st.stage.inserted = d.layer_end[s * d.n + st.layers_in];
        ++st.layers_in;
        d.control->force_rebuild = 1;
    }
    if (st.stage.stage == Stage::Done) st.running = 0;
}

/// Opening the baffle: the baffle contacts of one slot's particles lose their histories
/// (drop_baffle_history, as on the CPU). With only_slot < 0: those of every device-driven slot
/// whose stage check has just opened it (at the check of its open_step).
template <class FS, class V>
__global__ void drop_baffle_histories(V d, int only_slot) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (i >= d.total) return;
    const int64_t slot = i / d.n;
    if (only_slot >= 0) {
        if (slot != only_slot) return;
    } else {
        const SlotStatus& st = d.status[slot];
        if (!st.device_stages || st.stage.baffle_closed || st.stage.open_step != st.stage.counters.step) return;
    }
    const ParticleView p = view_of(d);
    drop_baffle_history<FS>(d.config[slot].funnel, p, i, WallHistoryView{d.wall_history + i, d.total});
}

}  // namespace kernels

}  // namespace hopper::cuda
