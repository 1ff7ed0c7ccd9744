#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/simd_real.hpp"
#include "physics/particle_forces.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// A touching pair waiting for its lane: bodies a < b, the entry of b in a's row and the
/// pair's tangential history.
struct PendingPair {
    int32_t a, b;
    int64_t own;
    Vec3 history;  ///< the copy its computation starts from (a's, or b's where a gets no forces)
};

/// Where a pair's results go: its history copies (entry own in a's row, mirror[own] in b's),
/// and the force and torque sums of its bodies that get forces here (a glued body or a ghost
/// gets none; each history copy a row uses is written).
struct PairTargets {
    Vec3* history;
    const int64_t* mirror;
    const uint8_t* gets;  ///< per particle: 1 where it gets forces here (moving, not a ghost)
    bool all_get;         ///< every particle gets forces
    Vec3* force;          ///< per particle, its sum so far
    Vec3* torque;

    bool gets_forces(int64_t i) const { return gets[i] != 0; }
};

/// Pairs q[0..count) (count <= kLanes) evaluated side by side, one per lane, by the physics
/// that pair_force runs on one (touching_pair): the same operations on the same values, so
/// each pair's force, torques and history have the scalar code's bits. Each pair's force and
/// torques are added to its bodies' sums, in queue order (a's: F and arm_a (n x F_t); b's: -F
/// and arm_b (n x F_t), as contact_torque's product), its histories written. Compiled for AVX2
/// and for plain x86-64, the processor's choosing one at load time; both give the same bits.
void add_pairs_in_lanes(const ForceParams& fp, const ParticleView& view, const PendingPair* q, int count,
                        const PairTargets& to);

/// The share of one pair that both of its rows read, one cache line: the force on body a (b
/// feels the opposite) and the torques' factors (PairForce): body k's torque is
/// arm_k * (n x F_t), multiplied in the force scalar by the row that reads it.
struct alignas(64) PairShare {
    Vec3 force_on_a;
    Vec3 n_cross_ft;
    Real arm_a = 0, arm_b = 0;
};

/// As add_pairs_in_lanes, but each pair's share goes into its slot (pair_slot[own]) instead.
void pairs_into_slots_in_lanes(const ForceParams& fp, const ParticleView& view, const PendingPair* q, int count,
                               const PairTargets& to, const int32_t* pair_slot, PairShare* slots);

/// The first entry of row i's own pairs (its last entries) whose partner is `limit` or above.
inline int64_t own_pairs_below(const ContactRows& rows, int64_t i, int64_t limit) {
    const int64_t begin = rows.row_start[i + 1] - (rows.first_pair[i + 1] - rows.first_pair[i]);
    int64_t k = rows.row_start[i + 1];
    while (k > begin && rows.partner[k - 1] >= limit) --k;
    return k;
}

/// Queues the touching pairs of row i's entries [begin, end) (its own pairs: partners above i)
/// for their lanes, with the history each starts from, and clears the histories of all (the
/// lanes overwrite the touching ones'): no branch on touching, which no predictor guesses.
/// With kAllGet every particle is moving and gets forces (no glued body, no ghost, none removed
/// since the rebuild), so the tests of who gets forces fold away.
template <bool kAllGet>
class PairQueue {
public:
    PairQueue(const ParticleView& view, const ContactRows& rows, const PairTargets& to)
        : m_partner(rows.partner.data()), m_mirror(to.mirror), m_active(view.active), m_gets(to.gets),
          m_x(view.x), m_radius(view.radius), m_history(to.history) {}

    /// Appends to pending[queued...] (room for end - begin more); returns the new count.
    HOPPER_FORCE_INLINE int64_t row(int64_t i, int64_t begin, int64_t end, PendingPair* pending, int64_t queued) const {
        // the arrays in members of this object: the stores below could alias the structs' fields
        const bool a_gets = kAllGet || m_gets[i] != 0, a_active = kAllGet || m_active[i] != 0;
        const Vec3 xi = m_x[i];
        const Real ri = m_radius[i];
        for (int64_t k = begin; k < end; ++k) {
            const int64_t j = m_partner[k], k_mirror = m_mirror[k];
            const bool b_gets = kAllGet || m_gets[j] != 0;
            if (!a_gets && !b_gets) continue;
            const bool b_active = kAllGet || m_active[j] != 0;
            const bool touches = a_active & b_active & !spheres_apart<Real>(norm2(xi - m_x[j]), ri + m_radius[j]);
            pending[queued] = {static_cast<int32_t>(i), static_cast<int32_t>(j), k, m_history[a_gets ? k : k_mirror]};
            queued += touches;
            if (a_gets) m_history[k] = Vec3{};
            if (b_gets) m_history[k_mirror] = Vec3{};
        }
        return queued;
    }

private:
    const int32_t* m_partner;
    const int64_t* m_mirror;
    const uint8_t* m_active;
    const uint8_t* m_gets;
    const Vec3* m_x;
    const Real* m_radius;
    Vec3* m_history;
};

/// The pairs of rows [begin, end) whose body b is at `end` or above (in a later thread's block),
/// each into its slot (zeros while open), kLanes at a time.
template <bool kAllGet>
void crossing_pairs_into_slots(const ForceParams& fp, const ParticleView& view, const ContactRows& rows,
                               const PairTargets& to, int64_t begin, int64_t end, std::vector<PendingPair>& queue,
                               PairShare* slots) {
    if (end == static_cast<int64_t>(rows.rows())) return;  // the last block: none
    const PairQueue<kAllGet> pairs(view, rows, to);
    const int32_t* const pair_slot = rows.pair_slot.data();
    int64_t queued = 0;
    for (int64_t i = begin; i < end; ++i) {
        const int64_t first = own_pairs_below(rows, i, end), row_end = rows.row_start[i + 1];
        if (first == row_end) continue;
        if (static_cast<int64_t>(queue.size()) < queued + row_end - first) queue.resize(queued + row_end - first + kLanes);
        for (int64_t k = first; k < row_end; ++k) slots[pair_slot[k]] = PairShare{};
        queued = pairs.row(i, first, row_end, queue.data(), queued);
    }
    for (int64_t q = 0; q < queued; q += kLanes)
        pairs_into_slots_in_lanes(fp, view, queue.data() + q, static_cast<int>(std::min<int64_t>(kLanes, queued - q)),
                                  to, pair_slot, slots);
}

/// The contacts of rows [begin, end) with their own pairs of partner below `end`, summed in
/// lanes: each sum gets its contributions in partner order (the pairs it is body b of come
/// from rows before its own), so the sums have the bits of a particle-by-particle loop. Open
/// pairs get their histories cleared, touching ones are queued (PairQueue), and the queue is
/// evaluated after each row while it holds a full set of lanes, so a pair's data are still in
/// cache. Once every pair of particle i is in its sums, finish(i) is called, in order of i.
template <bool kAllGet, class Finish>
void sum_rows_in_lanes(const ForceParams& fp, const ParticleView& view, const ContactRows& rows,
                       const PairTargets& to, int64_t begin, int64_t end, std::vector<PendingPair>& queue,
                       Finish&& finish) {
    const PairQueue<kAllGet> pairs(view, rows, to);
    const int64_t* const row_start = rows.row_start.data();
    const int64_t* const first_pair = rows.first_pair.data();
    const bool last_rows = end == static_cast<int64_t>(rows.rows());
    int64_t queued = 0, finished = begin;
    for (int64_t i = begin; i < end; ++i) {
        const int64_t row_end = last_rows ? row_start[i + 1] : own_pairs_below(rows, i, end);
        const int64_t own_begin = row_start[i + 1] - (first_pair[i + 1] - first_pair[i]);
        if (static_cast<int64_t>(queue.size()) < queued + row_end - own_begin)
            queue.resize(queued + row_end - own_begin + kLanes);
        PendingPair* const pending = queue.data();
        queued = pairs.row(i, own_begin, row_end, pending, queued);
        if (queued >= kLanes) {
            int64_t q = 0;
            for (; q + kLanes <= queued; q += kLanes) add_pairs_in_lanes(fp, view, pending + q, kLanes, to);
            for (int64_t r = q; r < queued; ++r) pending[r - q] = pending[r];  // fewer than kLanes
            queued -= q;
        }
        // the rows before the first pair still queued have every pair in their sums
        for (const int64_t complete = queued > 0 ? pending[0].a : i + 1; finished < complete; ++finished)
            finish(finished);
    }
    if (queued > 0) add_pairs_in_lanes(fp, view, queue.data(), static_cast<int>(queued), to);
    for (; finished < end; ++finished) finish(finished);
}

}  // namespace hopper
