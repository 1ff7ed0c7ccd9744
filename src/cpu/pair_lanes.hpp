#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/lanes.hpp"
#include "physics/particle_forces.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// The share of one pair that both of its rows read: the force on body a (b feels the
/// opposite) and the torques on a and on b.
struct PairShare {
    Vec3 force_on_a;
    Vec3 torque_on_a;
    Vec3 torque_on_b;
};

/// A touching pair waiting for its lane: bodies a < b, the entry of b in a's row and the
/// pair's tangential history.
struct PendingPair {
    int32_t a, b;
    int64_t own;
    Vec3 history;  ///< the copy its computation starts from (a's, or b's where a gets no forces)
};

/// Where a pair's results go: its history copies (entry own in a's row, mirror[own] in b's),
/// its slot in `pairs` (a's own pairs are the last entries of its row, in slot order), and
/// which of its rows get forces here (a glued body or a ghost gets none; each copy a row uses
/// is written).
struct PairTargets {
    Vec3* history;
    const int64_t* mirror;
    const int64_t* row_start;
    const int64_t* first_pair;
    PairShare* pairs;
    const uint8_t* active;
    const uint8_t* owned;  ///< null: every particle is owned

    bool gets_forces(int64_t i) const { return active[i] == kMovingParticle && (!owned || owned[i]); }
    int64_t slot(int64_t a, int64_t own) const { return own - row_start[a + 1] + first_pair[a + 1]; }
};

/// Whether bodies a < b touch: the test of pair_contribution, in its arithmetic.
inline bool pair_touches(const ParticleView& view, int64_t a, int64_t b) {
    const Real sum_r = view.radius[a] + view.radius[b];
    return !(norm2(view.x[a] - view.x[b]) >= sum_r * sum_r);
}

/// Pairs q[0..count) (count <= kLanes) evaluated side by side, one per lane, by the physics
/// that pair_contribution runs on one (touching_pair): the same operations on the same
/// values, so each pair's share and history have the scalar code's bits. Spare lanes repeat
/// the last pair and write nothing.
__attribute__((target("avx2"))) inline void evaluate_pairs_in_lanes(const ForceParams& fp, const ParticleView& view, const PendingPair* q,
                                    int count, const PairTargets& to) {
    int64_t a[kLanes], b[kLanes];
    for (int l = 0; l < kLanes; ++l) {
        const PendingPair& pair = q[l < count ? l : count - 1];
        a[l] = pair.a;
        b[l] = pair.b;
    }
    const auto gather = [](const int64_t* i, const Real* v) { return Lanes(v[i[0]], v[i[1]], v[i[2]], v[i[3]]); };
    const auto gather3 = [](const int64_t* i, const Vec3* v) {
        return Vec3T<Lanes>{Lanes(v[i[0]].x, v[i[1]].x, v[i[2]].x, v[i[3]].x),
                            Lanes(v[i[0]].y, v[i[1]].y, v[i[2]].y, v[i[3]].y),
                            Lanes(v[i[0]].z, v[i[1]].z, v[i[2]].z, v[i[3]].z)};
    };
    // a mask built by a comparison in vector registers (one stored lane by lane and read back
    // whole would stall on store forwarding)
    const auto glued = [&view](const int64_t* i) {
        const auto state = [&view](int64_t k) { return static_cast<double>(view.active[k]); };
        return Lanes(state(i[0]), state(i[1]), state(i[2]), state(i[3])) == Lanes(kFixedParticle);
    };
    PairBodies<Lanes, LaneMask> p{gather3(a, view.x) - gather3(b, view.x),
                                  Lanes{},
                                  gather(a, view.radius),
                                  gather(b, view.radius),
                                  gather(a, view.mass),
                                  gather(b, view.mass),
                                  glued(a),
                                  glued(b),
                                  gather3(a, view.v),
                                  gather3(b, view.v),
                                  gather3(a, view.omega),
                                  gather3(b, view.omega)};
    p.dist2 = norm2(p.d);
    const auto spare = [q, count](int l) { return q[l < count ? l : count - 1].history; };
    Vec3T<Lanes> hist{Lanes(spare(0).x, spare(1).x, spare(2).x, spare(3).x),
                      Lanes(spare(0).y, spare(1).y, spare(2).y, spare(3).y),
                      Lanes(spare(0).z, spare(1).z, spare(2).z, spare(3).z)};
    const PairForce<Lanes> f = touching_pair<true, Lanes, Lanes, LaneMask, Lanes>(fp, p, &hist);
    for (int l = 0; l < count; ++l) {
        const auto get = [l](const Vec3T<Lanes>& v) { return Vec3{v.x[l], v.y[l], v.z[l]}; };
        to.pairs[to.slot(q[l].a, q[l].own)] = {get(f.force_on_a), get(f.torque_on_a), get(f.torque_on_b)};
        if (to.gets_forces(q[l].a)) to.history[q[l].own] = get(hist);
        if (to.gets_forces(q[l].b)) to.history[to.mirror[q[l].own]] = get(hist);
    }
}

/// The pairs of rows [begin, end) (each in its body a's row, ContactRows::first_pair): every
/// pair gets the zeros of an open one, and the touching ones queue up, with the history they
/// start from, for their lanes to overwrite those. Queueing has no branch on touching (which
/// no predictor guesses); the queue is evaluated after each row while it holds a full set of
/// lanes, so a pair's data are still in cache when its lane runs.
inline void pairs_in_lanes(const ForceParams& fp, const ParticleView& view, const ContactRows& rows,
                           const PairTargets& to, int64_t begin, int64_t end, std::vector<PendingPair>& queue) {
    const int64_t* row_start = rows.row_start.data();
    const int32_t* partner = rows.partner.data();
    int64_t queued = 0;
    for (int64_t i = begin; i < end; ++i) {
        const int64_t own = to.first_pair[i + 1] - to.first_pair[i];
        if (static_cast<int64_t>(queue.size()) < queued + own) queue.resize(queued + own + kLanes);
        const bool a_gets = to.gets_forces(i);
        for (int64_t k = row_start[i + 1] - own; k < row_start[i + 1]; ++k) {
            const int64_t j = partner[k], k_mirror = to.mirror[k];
            const bool b_gets = to.gets_forces(j);
            if (!a_gets && !b_gets) continue;
            const bool touches = (view.active[i] != 0) & (view.active[j] != 0) & pair_touches(view, i, j);
            queue[queued] = {static_cast<int32_t>(i), static_cast<int32_t>(j), k, to.history[a_gets ? k : k_mirror]};
            queued += touches;
            to.pairs[to.slot(i, k)] = PairShare{};
            if (a_gets) to.history[k] = Vec3{};
            if (b_gets) to.history[k_mirror] = Vec3{};
        }
        if (queued < kLanes) continue;
        int64_t q = 0;
        for (; q + kLanes <= queued; q += kLanes) evaluate_pairs_in_lanes(fp, view, &queue[q], kLanes, to);
        std::copy(queue.begin() + q, queue.begin() + queued, queue.begin());
        queued -= q;
    }
    if (queued > 0) evaluate_pairs_in_lanes(fp, view, queue.data(), static_cast<int>(queued), to);
}

}  // namespace hopper
