#pragma once
// The kernels of a neighbour rebuild: cell keys, the reorder's gather, cell bounds, the rows.
#include "cuda/device_view.cuh"

namespace hopper::cuda {

namespace kernels {

template <class V>
__global__ void cell_keys(V d) {
    const int64_t i = blockIdx.x * int64_t(blockDim.x) + threadIdx.x;
    if (i >= d.total) return;
    const int64_t slot = i / d.n;
    // particles out of the simulation park in the slot's last cell: every slot keeps its own
    // index range through the sort
    uint32_t cell = d.grid.cells_per_slot - 1;
    const uint8_t s = d.active[i];
    if ((s == kActive || s == kGhost || s == kFixed) && d.status[slot].running) {
        const Vec3 x = d.position[i];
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
    const int64_t slot = t / d.n;
    const int64_t P = d.total;
    if (d.key_sorted[t] % g.cells_per_slot == g.cells_per_slot - 1) {
        // parked. A slot whose replica has ended keeps its rows: its particles are all parked,
        // so the stable sort left each where it was, and a shared pack that has settled waits
        // there, contacts and histories, until the host stores it (another slot's rebuild
        // must not drop them). A particle gone from a running slot has no row.
        const int64_t o = d.idx_sorted[t];
        const int32_t kept = d.status[slot].running ? 0 : d.count[cur][o];
        for (int e = 0; e < kept; ++e) {
            d.partner[nxt][e * P + t] = d.partner[cur][e * P + o];
            if constexpr (FS::kFriction) d.history[nxt][e * P + t] = d.history[cur][e * P + o];
        }
        d.count[nxt][t] = kept;
        return;
    }
    const Vec3 x = d.position[t];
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
                    if (norm2(d.position[j] - x) >= cut * cut) continue;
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

template <class V>
__global__ void finish_rebuild(V d) {
    Control& k = *d.control;
    k.parity = 1 - k.parity;
    k.force_rebuild = 0;
    ++k.rebuilds;
}

}  // namespace kernels

}  // namespace hopper::cuda
