#pragma once
// The DeviceEngine and its kernels, included by one device_engine_<precision>.cu per precision
// mode, which instantiates that mode's feature sets (HOPPER_INSTANTIATE_ENGINES).
#include "cuda/device_engine.hpp"

#include <cub/device/device_radix_sort.cuh>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>
#include <type_traits>

#include "core/bytes.hpp"
#include "core/error.hpp"
#include "model/features.hpp"
#include "physics/integration.hpp"
#include "physics/particle_forces.hpp"
#include "cuda/warp_lanes.hpp"
#include "state/padded_rows.hpp"

namespace hopper::cuda {

namespace {
constexpr int kBlock = 128;
constexpr uint32_t kNoCell = 0xffffffffu;
constexpr int64_t kMaxChunk = 250;  ///< steps captured in one graph at most

int blocks_for(int64_t n) { return static_cast<int>((n + kBlock - 1) / kBlock); }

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

/// Plain pointers and sizes for the kernels (passed by value).
struct DeviceView {
    Vec3 *x, *v, *w, *f, *t, *ref, *wall;
    Real *radius, *mass;
    uint8_t *state, *exited;
    int32_t* partner[2];
    int32_t* count[2];
    Vec3* history[2];
    uint32_t *key, *key_sorted;
    int32_t *idx, *idx_sorted, *cell_start, *cell_end;
    int64_t *id, *id_old;  ///< slot-local particle id at each position (now / before the reorder)
    SlotConfig* config;
    SlotStatus* status;
    SlotAccum* accum;
    Control* control;
    int64_t* layer_end;
    int64_t n, total;
    int slots;
    CellGridSpec grid;
    ForceParams fp;
    Real skin, half_skin2;
};

namespace kernels {

__device__ inline Real warp_max(Real v) {
    for (int o = 16; o > 0; o /= 2) v = fmax(v, __shfl_down_sync(0xffffffffu, v, o));
    return v;
}

/// The end of a step, run by one block after every block's exits and displacements are in:
/// per-slot step counters and exits, then the rebuild decision for the whole pool (read and
/// reset with atomics, which see every block's updates).
template <class V>
__device__ void end_step(V& d, cudaGraphConditionalHandle handle, int use_handle) {
    for (int s = threadIdx.x; s < d.slots; s += blockDim.x) {
        SlotStatus& st = d.status[s];
        const unsigned long long e = atomicExch(&d.accum[s].exits_step, 0ull);
        if (e > 0) atomicAdd(&d.control->exits_total, e);
        if (st.running) {
            StepCounters& c = st.stage.counters;
            ++c.step;
            if (e > 0) {
                c.exits += static_cast<int64_t>(e);
                c.last_exit_step = c.step;
            }
        }
    }
    if (threadIdx.x == 0) {
        Control& k = *d.control;
        const unsigned long long bits = atomicExch(&k.max_disp2_bits, 0ull);
        k.last_disp2_bits = bits;
        const Real disp2 = bits_double(bits);
        const int rebuild = k.force_rebuild || disp2 > d.half_skin2;
        k.rebuild = rebuild;
        k.blocks_done = 0;
        if (use_handle) cudaGraphSetConditional(handle, rebuild ? 1u : 0u);
    }
}

/// First half kick and drift; pending particles whose batch has entered become active; exits
/// below the orifice are counted per slot; the largest displacement since the last rebuild
/// is reduced for the rebuild decision, which the last block takes (end_step). With kAfterStep the previous step's second half kick
/// comes first, fused (the same operations in the same order as the kick kernel, so the bits
/// are those of two launches).
template <class FS, bool kAfterStep, class V>
__global__ void kick_drift(V d, cudaGraphConditionalHandle handle, int use_handle) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    Real disp2 = 0;
    if (i < d.total) {
        const int64_t slot = i / d.n;
        const SlotStatus& st = d.status[slot];
        uint8_t s = d.state[i];
        if constexpr (kAfterStep) {
            if (st.running && s == kActive) {
                const Real m = d.mass[i];
                half_kick<typename FS::StateReal>(d.v[i], d.f[i], 1 / m, d.fp.dt);
                if constexpr (FS::kFriction)
                    half_kick<typename FS::StateReal>(d.w[i], d.t[i], 1 / sphere_inertia(m, d.radius[i]), d.fp.dt);
            }
        }
        if (st.running && s == kPending && d.id[i] < st.stage.inserted) {
            s = kActive;
            d.state[i] = kActive;
        }
        if (st.running && s == kActive) {
            const Real dt = d.fp.dt;
            const Real m = d.mass[i];
            Vec3 v = d.v[i];
            half_kick<typename FS::StateReal>(v, d.f[i], 1 / m, dt);
            if constexpr (FS::kFriction) {
                Vec3 w = d.w[i];
                half_kick<typename FS::StateReal>(w, d.t[i], 1 / sphere_inertia(m, d.radius[i]), dt);
                d.w[i] = w;
            }
            Vec3 x = d.x[i];
            drift<typename FS::StateReal>(x, v, dt);
            d.x[i] = x;
            d.v[i] = v;
            const SlotConfig& c = d.config[slot];
            if (!d.exited[i] && x.z < c.exit_z) {
                d.exited[i] = 1;
                atomicAdd(&d.accum[slot].exits_step, 1ull);
            }
            if (x.z < c.removal_z) d.state[i] = kOut;  // out of the simulation from this step on
            else disp2 = norm2(x - d.ref[i]);
        }
    }
    disp2 = warp_max(disp2);
    if ((threadIdx.x & 31) == 0 && disp2 > 0)
        atomicMax(&d.control->max_disp2_bits, double_bits(disp2));
    // the last block to get here ends the step (one kernel node less per step)
    __shared__ bool last;
    __threadfence();
    __syncthreads();
    if (threadIdx.x == 0) last = atomicAdd(&d.control->blocks_done, 1u) == gridDim.x - 1;
    __syncthreads();
    if (last) end_step(d, handle, use_handle);
}

template <class V>
__global__ void cell_keys(V d) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (i >= d.total) return;
    const int64_t slot = i / d.n;
    // particles out of the simulation park in the slot's last cell: every slot keeps its own
    // index range through the sort
    uint32_t cell = d.grid.cells_per_slot - 1;
    const uint8_t s = d.state[i];
    if ((s == kActive || s == kGhost || s == kFixed) && d.status[slot].running) {
        const Vec3 x = d.x[i];
        cell = d.grid.cell(d.grid.cx(x.x), d.grid.cy(x.y), d.grid.cz(x.z));
    }
    d.key[i] = static_cast<uint32_t>(slot) * d.grid.cells_per_slot + cell;
    d.idx[i] = static_cast<int32_t>(i);
}

/// dst[t] = src[order[t]]: one field moved into cell order.
template <class T>
__global__ void gather(const T* src, T* dst, const int32_t* order, int64_t n) {
    const int64_t t = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (t < n) dst[t] = src[order[t]];
}

template <class V>
__global__ void cell_bounds(V d) {
    const int64_t k = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (k >= d.total) return;
    const uint32_t key = d.key_sorted[k];
    if (key % d.grid.cells_per_slot == d.grid.cells_per_slot - 1) return;  // parked
    if (k == 0 || d.key_sorted[k - 1] != key) d.cell_start[key] = static_cast<int32_t>(k);
    if (k == d.total - 1 || d.key_sorted[k + 1] != key) d.cell_end[key] = static_cast<int32_t>(k + 1);
}

/// New contact rows of the particle now at position t (the arrays are already in cell order):
/// partners within r_i + r_j + skin, sorted by partner id, written to the other row buffer;
/// each history carried over by partner id from the particle's old row, which sits at its old
/// position (a merge of two id-sorted lists, as on the CPU).
template <class FS, class V>
__global__ void build_rows(V d) {
    const int64_t t = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (t >= d.total) return;
    const int cur = d.control->parity, nxt = 1 - cur;
    const CellGridSpec& g = d.grid;
    if (d.key_sorted[t] % g.cells_per_slot == g.cells_per_slot - 1) {
        d.count[nxt][t] = 0;
        return;
    }
    const int64_t slot = t / d.n;
    const Vec3 x = d.x[t];
    const Real ri = d.radius[t];
    const int cx = g.cx(x.x), cy = g.cy(x.y), cz = g.cz(x.z);
    const uint32_t base = static_cast<uint32_t>(slot) * g.cells_per_slot;
    int32_t cand[kMaxRow];
    int64_t cand_id[kMaxRow];
    int c = 0;
    bool overflow = false;
    for (int z = max(cz - 1, 0); z <= min(cz + 1, g.nz - 1); ++z)
        for (int y = max(cy - 1, 0); y <= min(cy + 1, g.ny - 1); ++y)
            for (int xx = max(cx - 1, 0); xx <= min(cx + 1, g.nx - 1); ++xx) {
                const uint32_t cell = base + g.cell(xx, y, z);
                const int32_t end = d.cell_end[cell];
                for (int32_t j = d.cell_start[cell]; j < end; ++j) {
                    if (j == t) continue;
                    const Real cut = ri + d.radius[j] + d.skin;
                    if (norm2(d.x[j] - x) >= cut * cut) continue;
                    if (c < kMaxRow) {
                        cand[c] = j;
                        cand_id[c++] = d.id[j];
                    } else {
                        overflow = true;
                    }
                }
            }
    if (overflow) atomicOr(&d.control->overflow, 1);
    for (int a = 1; a < c; ++a) {  // insertion sort by partner id: rows are short
        const int32_t v = cand[a];
        const int64_t vid = cand_id[a];
        int b = a - 1;
        while (b >= 0 && cand_id[b] > vid) {
            cand[b + 1] = cand[b];
            cand_id[b + 1] = cand_id[b];
            --b;
        }
        cand[b + 1] = v;
        cand_id[b + 1] = vid;
    }
    const int64_t P = d.total;
    const int64_t o = d.idx_sorted[t];  // the particle's position before the reorder
    const int32_t old_count = d.count[cur][o];
    int32_t a = 0;
    for (int e = 0; e < c; ++e) {
        d.partner[nxt][e * P + t] = cand[e];
        if constexpr (FS::kFriction) {
            Vec3 h{};
            while (a < old_count && d.id_old[d.partner[cur][a * P + o]] < cand_id[e]) ++a;
            if (a < old_count && d.id_old[d.partner[cur][a * P + o]] == cand_id[e])
                h = d.history[cur][a * P + o];
            d.history[nxt][e * P + t] = h;
        }
    }
    d.count[nxt][t] = c;
    d.ref[t] = x;
}

/// Decomposition: the listed particles' refresh for another rank (present = state kActive).
template <class FS, class V>
__global__ void pack_ghosts(V d, const int32_t* idx, int64_t count, GhostUpdate<FS::kFriction>* out) {
    const int64_t k = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (k >= count) return;
    const int32_t i = idx[k];
    GhostUpdate<FS::kFriction> u;
    u.x = d.x[i];
    u.v = d.v[i];
    if constexpr (FS::kFriction) u.w = d.w[i];
    u.active = d.state[i] == kActive;
    out[k] = u;
}

/// Decomposition: another rank's refresh written into its ghosts here.
template <class FS, class V>
__global__ void unpack_ghosts(V d, const int32_t* idx, int64_t count, const GhostUpdate<FS::kFriction>* in) {
    const int64_t k = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (k >= count) return;
    const int32_t i = idx[k];
    const GhostUpdate<FS::kFriction> u = in[k];
    d.x[i] = u.x;
    d.v[i] = u.v;
    if constexpr (FS::kFriction) d.w[i] = u.w;
    d.state[i] = u.active ? kGhost : kOut;
}

template <class V>
__global__ void finish_rebuild(V d) {
    Control& k = *d.control;
    k.parity = 1 - k.parity;
    k.force_rebuild = 0;
    ++k.rebuilds;
}

template <int G>
using Lanes = std::conditional_t<G == 1, SingleLane, WarpLanes<G>>;

template <int G>
__device__ Lanes<G> lanes_of_thread(unsigned thread) {
    if constexpr (G == 1) return SingleLane{};
    else return WarpLanes<G>::of_thread(thread);
}

/// Forces and torques: G lanes per particle share its row (the particles are stored in cell
/// order, so a warp's loads are close together), summed by particle_forces, the function the
/// CPU loop calls, in the CPU's order (pairs oriented by id). Many lanes hide the latency of a
/// small scene; one lane per particle moves the fewest bytes in a full pool.
#if HOPPER_FORCES_MIN_BLOCKS > 0
// fewer registers per thread, more warps in flight to hide the partners' load latency: the
// friction kernel takes 106 registers unbounded (4 blocks of 128 per SM), 96 with 5 blocks
// (CMake HOPPER_CUDA_FORCES_MIN_BLOCKS; a few bytes spilled, the same arithmetic)
#define HOPPER_FORCES_BOUNDS __launch_bounds__(kBlock, HOPPER_FORCES_MIN_BLOCKS)
#else
#define HOPPER_FORCES_BOUNDS
#endif

template <class FS, int G, class V>
__global__ void HOPPER_FORCES_BOUNDS forces(V d) {
    // G lanes per particle; the arrays are in cell order, so neighbours are close in memory
    const int64_t i = (blockIdx.x * int64_t(blockDim.x) + threadIdx.x) / G;
    if (i >= d.total) return;
    if (d.state[i] != kActive) return;
    const int64_t slot = i / d.n;
    const SlotStatus& st = d.status[slot];
    if (!st.running) return;
    const int cur = d.control->parity;
    const ParticleView p{d.x, d.v, FS::kFriction ? d.w : nullptr, d.radius, d.mass, d.state, d.id};
    const RowView row{d.partner[cur], FS::kFriction ? d.history[cur] : nullptr, i, d.total,
                      d.count[cur][i]};
    const WallHistoryView wall{FS::kFriction ? d.wall + i : nullptr, d.total};
    const Lanes<G> lanes = lanes_of_thread<G>(threadIdx.x);
    const ForceTorque ft = particle_forces<FS>(d.fp, d.config[slot].funnel,
                                               st.stage.baffle_closed, p, i, row, wall, lanes);
    if (lanes.rank() != 0) return;
    d.f[i] = ft.force;
    if constexpr (FS::kFriction) d.t[i] = ft.torque;
}

template <class FS, class V>
__global__ void kick(V d) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (i >= d.total || d.state[i] != kActive || !d.status[i / d.n].running) return;
    const Real m = d.mass[i];
    half_kick<typename FS::StateReal>(d.v[i], d.f[i], 1 / m, d.fp.dt);
    if constexpr (FS::kFriction) half_kick<typename FS::StateReal>(d.w[i], d.t[i], 1 / sphere_inertia(m, d.radius[i]), d.fp.dt);
}

/// Each active particle's part of its slot's Observation (integer sums and maxima: the
/// result does not depend on the order of the atomics).
template <class FS, class V>
__global__ void observe(V d) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (i >= d.total || d.state[i] != kActive) return;
    const int64_t slot = i / d.n;
    if (!d.status[slot].running) return;
    const SlotConfig& c = d.config[slot];
    const Vec3 w = FS::kFriction ? d.w[i] : Vec3{};
    const ParticleObservation o = observe_particle(c.funnel, d.x[i], d.v[i], w, d.radius[i],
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
        const ParticleView p{d.x, d.v, nullptr, d.radius, d.mass, d.state, d.id};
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
    const ParticleView p{d.x, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
    drop_baffle_history<FS>(d.config[slot].funnel, p, i, WallHistoryView{d.wall + i, d.total});
}

}  // namespace kernels

// ---------------------------------------------------------------------------------------------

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
    m_x.resize(P);
    m_v.resize(P);
    m_f.resize(P);
    m_ref.resize(P);
    m_radius.resize(P);
    m_mass.resize(P);
    m_state.resize(P);
    m_exited.resize(P);
    m_state.fill_zero(P, 0, m_stream);
    if constexpr (FS::kFriction) {
        m_w.resize(P);
        m_t.resize(P);
        m_wall.resize(P * kWallSlots);
    }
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
    m_scratch_vec.resize(P);
    m_scratch_real.resize(P);
    m_scratch_byte.resize(P);
    m_id_order.resize(static_cast<std::size_t>(m_n));
    std::iota(m_id_order.begin(), m_id_order.end(), int64_t(0));
    for (int s = 0; s < slots; ++s) reset_ids(s);
    m_cell_start.resize(keys);
    m_cell_end.resize(keys);
    HOPPER_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(
        nullptr, m_sort_temp_bytes, m_key.data(), m_key_sorted.data(), m_idx.data(),
        m_idx_sorted.data(), static_cast<int>(P), 0, m_key_bits, m_stream));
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
    d.x = m_x.data();
    d.v = m_v.data();
    d.w = m_w.data();
    d.f = m_f.data();
    d.t = m_t.data();
    d.ref = m_ref.data();
    d.wall = m_wall.data();
    d.radius = m_radius.data();
    d.mass = m_mass.data();
    d.state = m_state.data();
    d.exited = m_exited.data();
    for (int b = 0; b < 2; ++b) {
        d.partner[b] = m_partner[b].data();
        d.count[b] = m_count[b].data();
        d.history[b] = m_history[b].data();
    }
    d.key = m_key.data();
    d.key_sorted = m_key_sorted.data();
    d.idx = m_idx.data();
    d.idx_sorted = m_idx_sorted.data();
    d.cell_start = m_cell_start.data();
    d.cell_end = m_cell_end.data();
    d.id = m_id.data();
    d.id_old = m_id_old.data();
    d.config = m_config.data();
    d.status = m_status.data();
    d.accum = m_accum.data();
    d.control = m_control.data();
    d.layer_end = m_layer_end.data();
    d.n = m_n;
    d.total = m_total;
    d.slots = m_slots;
    d.grid = m_grid;
    d.fp = force_params(m_shared);
    d.skin = m_shared.skin;
    const Real half_skin = m_shared.skin / 2;
    d.half_skin2 = half_skin * half_skin;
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

// ---- the rebuild, captured once --------------------------------------------------------------

/// Moves one per-particle field into the sorted order (through a scratch buffer, so the graph's
/// pointers stay fixed).
template <class FS>
template <class T>
void DeviceEngine<FS>::reorder(T* field, T* scratch) {
    const std::size_t n = static_cast<std::size_t>(m_total);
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
    for (DeviceBuffer<Vec3>* f : {&m_x, &m_v, &m_f}) reorder(f->data(), m_scratch_vec.data());
    reorder(m_radius.data(), m_scratch_real.data());
    reorder(m_mass.data(), m_scratch_real.data());
    reorder(m_state.data(), m_scratch_byte.data());
    reorder(m_exited.data(), m_scratch_byte.data());
    if constexpr (FS::kFriction) {
        reorder(m_w.data(), m_scratch_vec.data());
        reorder(m_t.data(), m_scratch_vec.data());
        for (int s = 0; s < kWallSlots; ++s) reorder(m_wall.data() + s * P, m_scratch_vec.data());
    }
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

template <class FS>
template <class Self, class Fn>
void DeviceEngine<FS>::visit_buffers(Self& e, bool with_scratch, Fn&& fn) {
    fn("x", e.m_x);
    fn("v", e.m_v);
    fn("w", e.m_w);
    fn("f", e.m_f);
    fn("t", e.m_t);
    fn("ref", e.m_ref);
    fn("wall", e.m_wall);
    fn("radius", e.m_radius);
    fn("mass", e.m_mass);
    fn("state", e.m_state);
    fn("exited", e.m_exited);
    for (int k = 0; k < 2; ++k) {
        const std::string b = std::to_string(k);
        fn("partner" + b, e.m_partner[k]);
        fn("count" + b, e.m_count[k]);
        fn("history" + b, e.m_history[k]);
    }
    fn("key", e.m_key);
    fn("idx", e.m_idx);
    fn("cell_start", e.m_cell_start);
    fn("cell_end", e.m_cell_end);
    fn("id", e.m_id);
    fn("config", e.m_config);
    fn("status", e.m_status);
    fn("accum", e.m_accum);
    fn("control", e.m_control);
    fn("layer_end", e.m_layer_end);
    if (!with_scratch) return;
    fn("key_sorted", e.m_key_sorted);
    fn("idx_sorted", e.m_idx_sorted);
    fn("id_old", e.m_id_old);
    fn("sort_temp", e.m_sort_temp);
    fn("scratch_vec", e.m_scratch_vec);
    fn("scratch_real", e.m_scratch_real);
    fn("scratch_byte", e.m_scratch_byte);
}

template <class FS>
std::size_t DeviceEngine<FS>::device_bytes() const {
    std::size_t b = 0;
    visit_buffers(*this, true, [&](const std::string&, const auto& buffer) { b += buffer.bytes(); });
    return b;
}

namespace {
/// Buffers a rebuild writes before it reads them: a saved engine need not keep them.
bool rebuilt_each_time(const std::string& name) {
    return name == "key" || name == "idx" || name == "cell_start" || name == "cell_end";
}
/// The two row buffers: only the current one is saved, and only its used entries.
bool row_buffer(const std::string& name) {
    return name.rfind("partner", 0) == 0 || name.rfind("count", 0) == 0 || name.rfind("history", 0) == 0;
}
}  // namespace

template <class FS>
void DeviceEngine<FS>::save_image(Image& out) {
    out.clear();
    visit_buffers(*this, false, [&](const std::string& name, auto& buffer) {
        if (rebuilt_each_time(name) || row_buffer(name)) return;
        std::vector<uint8_t> bytes(buffer.bytes());
        if (!bytes.empty())
            HOPPER_CUDA_CHECK(cudaMemcpyAsync(bytes.data(), buffer.data(), bytes.size(),
                                              cudaMemcpyDeviceToHost, m_stream));
        out.emplace_back(name, std::move(bytes));
    });
    // the current rows, their used entries only (a tenth to a quarter of the padded bytes)
    Control k;
    m_control.download(&k, 1, 0, m_stream);
    synchronize();
    const int cur = k.parity;
    const std::size_t P = static_cast<std::size_t>(m_total);
    std::vector<int32_t> count(P), partner(P * kMaxRow);
    m_count[cur].download(count.data(), P, 0, m_stream);
    m_partner[cur].download(partner.data(), partner.size(), 0, m_stream);
    std::vector<Vec3> history;
    if constexpr (FS::kFriction) {
        history.resize(P * kMaxRow);
        m_history[cur].download(history.data(), history.size(), 0, m_stream);
    }
    synchronize();
    out.emplace_back("rows_count", to_bytes<uint8_t>(count));
    out.emplace_back("rows_partner", to_bytes<uint8_t>(pack_padded_rows(partner, count)));
    if constexpr (FS::kFriction) out.emplace_back("rows_history", to_bytes<uint8_t>(pack_padded_rows(history, count)));
    std::vector<uint8_t> host(sizeof m_exits_seen);
    std::memcpy(host.data(), &m_exits_seen, sizeof m_exits_seen);
    out.emplace_back("host_exits_seen", std::move(host));
}

template <class FS>
void DeviceEngine<FS>::load_image(const Image& in) {
    std::map<std::string, const std::vector<uint8_t>*> by_name;
    for (const auto& [name, bytes] : in) by_name[name] = &bytes;
    auto find = [&](const std::string& name, std::size_t bytes) -> const std::vector<uint8_t>& {
        const auto it = by_name.find(name);
        if (it == by_name.end() || (bytes != 0 && it->second->size() != bytes))
            throw RunError("the saved replica pool does not fit this one (its buffer '" + name +
                           "' is missing or of another size)");
        return *it->second;
    };
    std::memcpy(&m_exits_seen, find("host_exits_seen", sizeof m_exits_seen).data(), sizeof m_exits_seen);
    visit_buffers(*this, false, [&](const std::string& name, auto& buffer) {
        if (rebuilt_each_time(name) || row_buffer(name)) return;
        const uint8_t* bytes = find(name, buffer.bytes()).data();
        if (buffer.bytes() > 0)
            HOPPER_CUDA_CHECK(cudaMemcpyAsync(buffer.data(), bytes, buffer.bytes(),
                                              cudaMemcpyHostToDevice, m_stream));
    });
    Control k;
    std::memcpy(&k, find("control", sizeof(Control)).data(), sizeof(Control));
    const int cur = k.parity;
    const std::size_t P = static_cast<std::size_t>(m_total);
    const std::vector<int32_t> count = from_bytes<int32_t>(find("rows_count", P * sizeof(int32_t)));
    const std::vector<int32_t> partner =
        unpack_padded_rows(from_bytes<int32_t>(find("rows_partner", 0)), count, kMaxRow);
    m_count[cur].upload(count.data(), P, 0, m_stream);
    m_partner[cur].upload(partner.data(), partner.size(), 0, m_stream);
    m_count[1 - cur].fill_zero(P, 0, m_stream);  // written by the next rebuild before it is read
    if constexpr (FS::kFriction) {
        const std::vector<Vec3> history =
            unpack_padded_rows(from_bytes<Vec3>(find("rows_history", 0)), count, kMaxRow);
        m_history[cur].upload(history.data(), history.size(), 0, m_stream);
    }
    synchronize();  // the host vectors go out of scope
}

// ---- decomposition ----------------------------------------------------------------------------

template <class FS>
FirstHalfStep DeviceEngine<FS>::first_half_step() {
    const DeviceView d = view();
    kernels::kick_drift<FS, false><<<blocks_for(m_total), kBlock, 0, m_stream>>>(d, cudaGraphConditionalHandle{}, 0);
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
    kernels::kick<FS><<<blocks_for(m_total), kBlock, 0, m_stream>>>(d);
    HOPPER_CUDA_LAUNCHED();
}

template <class FS>
void DeviceEngine<FS>::pack_ghosts(const int32_t* idx, int64_t count, Update* out) {
    if (count == 0) return;
    kernels::pack_ghosts<FS><<<blocks_for(count), kBlock, 0, m_stream>>>(view(), idx, count, out);
    HOPPER_CUDA_LAUNCHED();
}

template <class FS>
void DeviceEngine<FS>::unpack_ghosts(const int32_t* idx, int64_t count, const Update* in) {
    if (count == 0) return;
    kernels::unpack_ghosts<FS><<<blocks_for(count), kBlock, 0, m_stream>>>(view(), idx, count, in);
    HOPPER_CUDA_LAUNCHED();
}

// ---- host-driven slots -------------------------------------------------------------------------

template <class FS>
void DeviceEngine<FS>::load_slot(int slot, const ParticleStore& p, const ContactRows& rows,
                                 const StepCounters& counters, bool baffle_closed, bool rebuild,
                                 const std::vector<uint8_t>* owned) {
    const int64_t n = m_n, base = slot * n, P = m_total;
    std::vector<Vec3> x(n), v(n), f(n), w(n), t(n), wall(n * kWallSlots);
    std::vector<Real> radius(n, 1), mass(n, 1);
    std::vector<uint8_t> state(n, kOut), exited(n, 1);
    std::vector<int32_t> count(n, 0), partner(n * kMaxRow, 0);
    std::vector<Vec3> history(FS::kFriction ? n * kMaxRow : 0);
    for (std::size_t a = 0; a < p.size(); ++a) {
        const int64_t id = p.id[a];
        if (id < 0 || id >= n)
            throw RunError("particle id " + std::to_string(id) +
                           " is outside the GPU slot's capacity " + std::to_string(n));
        x[id] = p.position[a];
        v[id] = p.velocity[a];
        f[id] = p.force[a];
        radius[id] = p.radius[a];
        mass[id] = p.mass[a];
        state[id] = !p.active[a] ? kOut
                    : p.active[a] == kFixedParticle ? kFixed
                    : owned && !(*owned)[a] ? kGhost : kActive;
        exited[id] = p.exited[a];
        if constexpr (FS::kFriction) {
            w[id] = p.omega[a];
            t[id] = p.torque[a];
            for (int s = 0; s < kWallSlots; ++s) wall[s * n + id] = p.wall_history[a * kWallSlots + s];
        }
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
    m_x.upload(x.data(), n, base, m_stream);
    m_v.upload(v.data(), n, base, m_stream);
    m_f.upload(f.data(), n, base, m_stream);
    m_ref.upload(x.data(), n, base, m_stream);
    m_radius.upload(radius.data(), n, base, m_stream);
    m_mass.upload(mass.data(), n, base, m_stream);
    m_state.upload(state.data(), n, base, m_stream);
    reset_ids(slot);  // uploaded in id order
    m_exited.upload(exited.data(), n, base, m_stream);
    if constexpr (FS::kFriction) {
        m_w.upload(w.data(), n, base, m_stream);
        m_t.upload(t.data(), n, base, m_stream);
        for (int s = 0; s < kWallSlots; ++s) m_wall.upload(&wall[s * n], n, s * P + base, m_stream);
    }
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
    std::vector<Vec3> x(n), v(n), f(n), w(n), t(n), wall(n * kWallSlots);
    std::vector<Real> radius(n), mass(n);
    std::vector<uint8_t> state(n), exited(n);
    std::vector<int32_t> count(n), partner(n * kMaxRow);
    std::vector<Vec3> history(FS::kFriction ? n * kMaxRow : 0);
    std::vector<int64_t> id_at(n);
    Control k;
    m_control.download(&k, 1, 0, m_stream);
    synchronize();
    const int cur = k.parity;
    m_id.download(id_at.data(), n, base, m_stream);
    m_x.download(x.data(), n, base, m_stream);
    m_v.download(v.data(), n, base, m_stream);
    m_f.download(f.data(), n, base, m_stream);
    m_radius.download(radius.data(), n, base, m_stream);
    m_mass.download(mass.data(), n, base, m_stream);
    m_state.download(state.data(), n, base, m_stream);
    m_exited.download(exited.data(), n, base, m_stream);
    if constexpr (FS::kFriction) {
        m_w.download(w.data(), n, base, m_stream);
        m_t.download(t.data(), n, base, m_stream);
        for (int s = 0; s < kWallSlots; ++s) m_wall.download(&wall[s * n], n, s * P + base, m_stream);
    }
    m_count[cur].download(count.data(), n, base, m_stream);
    for (int e = 0; e < kMaxRow; ++e) {
        m_partner[cur].download(&partner[e * n], n, e * P + base, m_stream);
        if constexpr (FS::kFriction) m_history[cur].download(&history[e * n], n, e * P + base, m_stream);
    }
    synchronize();

    const bool rotation = FS::kFriction;
    p = ParticleStore{};
    p.rotation = rotation;
    rows.clear();
    // the slot is in cell order: position k holds particle id_at[k]; the store is in id order
    std::vector<int64_t> at(n);
    for (int64_t k = 0; k < n; ++k) at[id_at[k]] = k;
    std::vector<int32_t> index_of(n, -1);
    for (int64_t id = 0; id < n; ++id) {
        const int64_t q = at[id];
        if (state[q] != kActive && state[q] != kFixed) continue;
        index_of[id] = static_cast<int32_t>(p.size());
        p.append(id, x[q], v[q], w[q], radius[q], mass[q], Vec3{});
        p.active.back() = state[q];  // kMovingParticle or kFixedParticle
        p.force.back() = f[q];
        p.exited.back() = exited[q];
        if constexpr (FS::kFriction) {
            p.torque.back() = t[q];
            for (int s = 0; s < kWallSlots; ++s)
                p.wall_history[(p.size() - 1) * kWallSlots + s] = wall[s * n + q];
        }
    }
    for (int64_t id = 0; id < n; ++id) {
        const int64_t q = at[id];
        if (state[q] != kActive && state[q] != kFixed) continue;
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
        kernels::drop_baffle_histories<FS><<<blocks_for(m_total), kBlock, 0, m_stream>>>(view(), slot);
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
    const int64_t n = m_n, base = slot * n, P = m_total;
    if (static_cast<int64_t>(p.size()) != n)
        throw RunError("a pour plan of " + std::to_string(p.size()) +
                       " particles does not fit a slot of " + std::to_string(n));
    std::vector<uint8_t> state(n), exited(n, 0);
    for (int64_t i = 0; i < n; ++i)
        state[i] = p.active[i] == kFixedParticle ? kFixed : i < plan.layer_end[0] ? kActive : kPending;
    std::vector<int64_t> layer_end(n, n);
    std::copy(plan.layer_end.begin(), plan.layer_end.end(), layer_end.begin());
    m_x.upload(p.position.data(), n, base, m_stream);
    m_v.upload(p.velocity.data(), n, base, m_stream);
    m_f.upload(p.force.data(), n, base, m_stream);
    m_ref.upload(p.position.data(), n, base, m_stream);
    m_radius.upload(p.radius.data(), n, base, m_stream);
    m_mass.upload(p.mass.data(), n, base, m_stream);
    m_state.upload(state.data(), n, base, m_stream);
    reset_ids(slot);  // uploaded in id order
    m_exited.upload(exited.data(), n, base, m_stream);
    if constexpr (FS::kFriction) {
        m_w.upload(p.omega.data(), n, base, m_stream);
        m_t.fill_zero(n, base, m_stream);
        for (int s = 0; s < kWallSlots; ++s) m_wall.fill_zero(n, s * P + base, m_stream);
    }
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

#define HOPPER_INSTANTIATE_ENGINES(P)                          \
    template class DeviceEngine<FeatureSet<true, true, P>>;   \
    template class DeviceEngine<FeatureSet<true, false, P>>;  \
    template class DeviceEngine<FeatureSet<false, true, P>>;  \
    template class DeviceEngine<FeatureSet<false, false, P>>;

}  // namespace hopper::cuda
