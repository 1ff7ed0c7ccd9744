#pragma once
#include <cstdint>
#include <vector>

#include "core/simd_real.hpp"
#include "cpu/half_list.hpp"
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
/// and the force and torque sums of its bodies: only of those in this thread's block [begin,
/// end) that get forces here (a glued body or a ghost gets none; each history copy a row uses
/// is written, by the thread whose block holds the row).
struct PairTargets {
    Vec3* history;
    const int64_t* mirror;
    const uint8_t* gets;  ///< per particle: 1 where it gets forces here (moving, not a ghost)
    bool all_get;         ///< every particle gets forces
    Vec3* force;          ///< per particle, its sum so far
    Vec3* torque;
    int64_t begin, end;   ///< the block

    /// Whether particle i's sum and its row's history copies are written here.
    bool writes(int64_t i) const { return (all_get || gets[i] != 0) && begin <= i && i < end; }
};

/// Pairs q[0..count) (count <= kLanes) evaluated side by side, one per lane, by the physics
/// that pair_force runs on one (touching_pair): the same operations on the same values, so
/// each pair's force, torques and history have the scalar code's bits. Each pair's force and
/// torques are added to the sums of its bodies written here, in queue order (a's: F and
/// arm_a (n x F_t); b's: -F and arm_b (n x F_t), as contact_torque's product), and their
/// history copies written. Compiled for AVX2 and for plain x86-64, the processor's choosing one
/// at load time; both give the same bits.
void add_pairs_in_lanes(const ForceParams& fp, const ParticleView& view, const PendingPair* q, int count,
                        const PairTargets& to);

/// The first entry of row i's own pairs (its last entries) whose partner is `limit` or above.
inline int64_t own_pairs_below(const ContactRows& rows, const HalfList& half, int64_t i, int64_t limit) {
    const int64_t begin = half.own_begin(rows, i);
    int64_t k = rows.row_start[i + 1];
    while (k > begin && rows.partner[k - 1] >= limit) --k;
    return k;
}

/// The end of row i's first entries whose partner is below `limit`.
inline int64_t partners_below(const ContactRows& rows, int64_t i, int64_t limit) {
    int64_t k = rows.row_start[i];
    while (k < rows.row_start[i + 1] && rows.partner[k] < limit) ++k;
    return k;
}

/// Queues touching pairs for their lanes, with the history each starts from (the copy of a
/// body written here), and clears the copies written here of all (the lanes overwrite the
/// touching ones'): no branch on touching, which no predictor guesses. With kAllGet every
/// particle is moving and gets forces (no glued body, no ghost, none removed since the
/// rebuild), so the tests of who gets forces fold away.
template <bool kAllGet>
class PairQueue {
public:
    PairQueue(const ParticleView& view, const ContactRows& rows, const PairTargets& to)
        : m_view(view), m_partner(rows.partner.data()), m_mirror(to.mirror), m_gets(to.gets), m_history(to.history) {}

    /// Row a's own entries [begin, end) (partners above a); with kPartnersHere their partners
    /// are in the block too, else in a later one (their sides are not written here). Appends
    /// to pending[queued...] (room for end - begin more) and returns the new count.
    template <bool kPartnersHere>
    HOPPER_FORCE_INLINE int64_t own(int64_t a, int64_t begin, int64_t end, PendingPair* pending, int64_t queued) const {
        const bool a_gets = kAllGet || m_gets[a] != 0, a_active = kAllGet || m_view.active[a] != 0;
        const Vec3 xa = m_view.position[a];
        const Real ra = m_view.radius[a];
        for (int64_t k = begin; k < end; ++k) {
            const int64_t j = m_partner[k], k_mirror = m_mirror[k];
            const bool b_gets = kPartnersHere && (kAllGet || m_gets[j] != 0);
            if (!a_gets && !b_gets) continue;
            const bool b_active = kAllGet || m_view.active[j] != 0;
            const bool touches = a_active & b_active & !spheres_apart<Real>(norm2(xa - m_view.position[j]), ra + m_view.radius[j]);
            pending[queued] = {static_cast<int32_t>(a), static_cast<int32_t>(j), k, m_history[a_gets ? k : k_mirror]};
            queued += touches;
            if (a_gets) m_history[k] = Vec3{};
            if (b_gets) m_history[k_mirror] = Vec3{};
        }
        return queued;
    }

    /// Row b's entries [begin, end) whose partners a (below b) are in an earlier block: only
    /// b's side is written here.
    int64_t partners(int64_t b, int64_t begin, int64_t end, PendingPair* pending, int64_t queued) const {
        if (!kAllGet && m_gets[b] == 0) return queued;
        const Vec3 xb = m_view.position[b];
        const Real rb = m_view.radius[b];
        for (int64_t k = begin; k < end; ++k) {
            const int64_t a = m_partner[k];
            const bool touches = (kAllGet || (m_view.active[a] != 0 && m_view.active[b] != 0)) &&
                                 !spheres_apart<Real>(norm2(m_view.position[a] - xb), m_view.radius[a] + rb);
            pending[queued] = {static_cast<int32_t>(a), static_cast<int32_t>(b), m_mirror[k], m_history[k]};
            queued += touches;
            m_history[k] = Vec3{};
        }
        return queued;
    }

private:
    const ParticleView m_view;
    const int32_t* m_partner;
    const int64_t* m_mirror;
    const uint8_t* m_gets;
    Vec3* m_history;
};

/// Sums the contacts of the block [to.begin, to.end) of rows as its pairs go by, in lanes: each
/// sum gets its contributions in partner order (a pair with a partner in an earlier block
/// first, then the pairs it is body b of, from rows before its own, then its own), so the
/// sums have the bits of a particle-by-particle loop. A pair between two blocks is computed by
/// both of their threads, each writing its own body's side. Open pairs get their histories
/// cleared, touching ones are queued (PairQueue), and the queue is evaluated after each row
/// while it holds a full set of lanes, so a pair's data are still in cache. Once every pair of
/// particle i is in its sum, finish(i) is called, in order of i.
template <bool kAllGet, class Finish>
void sum_block_in_lanes(const ForceParams& fp, const ParticleView& view, const ContactRows& rows, const HalfList& half,
                        const PairTargets& to, std::vector<PendingPair>& queue, Finish&& finish) {
    const PairQueue<kAllGet> pairs(view, rows, to);
    const int64_t* const row_start = rows.row_start.data();
    const int64_t begin = to.begin, end = to.end;
    const bool first_block = begin == 0, last_block = end == static_cast<int64_t>(rows.rows());
    const auto room = [&](int64_t queued, int64_t more) {
        if (static_cast<int64_t>(queue.size()) < queued + more) queue.resize(queued + more + kLanes);
        return queue.data();
    };
    const auto evaluate_full_lanes = [&](int64_t queued) {
        PendingPair* const pending = queue.data();
        int64_t q = 0;
        for (; q + kLanes <= queued; q += kLanes) add_pairs_in_lanes(fp, view, pending + q, kLanes, to);
        for (int64_t r = q; r < queued; ++r) pending[r - q] = pending[r];  // fewer than kLanes
        return queued - q;
    };
    int64_t queued = 0;
    if (!first_block) {  // the pairs from earlier blocks, before any of this block's
        for (int64_t b = begin; b < end; ++b) {
            const int64_t k_end = partners_below(rows, b, begin);
            queued = pairs.partners(b, row_start[b], k_end, room(queued, k_end - row_start[b]), queued);
        }
        queued = evaluate_full_lanes(queued);
        if (queued > 0) add_pairs_in_lanes(fp, view, queue.data(), static_cast<int>(queued), to);
        queued = 0;
    }
    int64_t finished = begin;
    for (int64_t a = begin; a < end; ++a) {
        const int64_t own_begin = half.own_begin(rows, a);
        const int64_t here_end = last_block ? row_start[a + 1] : own_pairs_below(rows, half, a, end);
        PendingPair* const pending = room(queued, row_start[a + 1] - own_begin);
        queued = pairs.template own<true>(a, own_begin, here_end, pending, queued);
        if (!last_block) queued = pairs.template own<false>(a, here_end, row_start[a + 1], pending, queued);
        if (queued >= kLanes) queued = evaluate_full_lanes(queued);
        // the rows before the first pair still queued have every pair in their sums
        for (const int64_t complete = queued > 0 ? queue[0].a : a + 1; finished < complete; ++finished)
            finish(finished);
    }
    if (queued > 0) add_pairs_in_lanes(fp, view, queue.data(), static_cast<int>(queued), to);
    for (; finished < end; ++finished) finish(finished);
}

}  // namespace hopper
