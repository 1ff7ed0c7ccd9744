#include "cpu/pair_lanes.hpp"

namespace hopper {
namespace {

/// Pairs q[0..count) (count <= kLanes) evaluated side by side, one per lane, by the physics
/// that pair_force runs on one (touching_pair): the same operations on the same
/// values, so each pair's share and history have the scalar code's bits. Spare lanes repeat
/// the last pair and write nothing.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default"), noinline))
#endif
void evaluate_pairs_in_lanes(const ForceParams& fp, const ParticleView& view, const PendingPair* q,
                                    int count, const PairTargets& to) {
    int64_t a[kLanes], b[kLanes];
    for (int l = 0; l < kLanes; ++l) {
        const PendingPair& pair = q[l < count ? l : count - 1];
        a[l] = pair.a;
        b[l] = pair.b;
    }
    const auto gather = [](const int64_t* i, const Real* v) { return SimdReal::from([&](int l) { return v[i[l]]; }); };
    const auto gather3 = [](const int64_t* i, const Vec3* v) {
        return Vec3T<SimdReal>{SimdReal::from([&](int l) { return v[i[l]].x; }), SimdReal::from([&](int l) { return v[i[l]].y; }),
                            SimdReal::from([&](int l) { return v[i[l]].z; })};
    };
    // a mask from a comparison in vector registers (one stored lane by lane would stall)
    const auto glued = [&view](const int64_t* i) {
        return SimdReal::from([&](int l) { return static_cast<double>(view.active[i[l]]); }) == SimdReal(kFixedParticle);
    };
    PairBodies<SimdReal, SimdMask> p{gather3(a, view.x) - gather3(b, view.x),
                                  SimdReal{},
                                  gather(a, view.radius),
                                  gather(b, view.radius),
                                  gather(a, view.mass),
                                  gather(b, view.mass),
                                  glued(a),
                                  glued(b),
                                  gather3(a, view.v) - gather3(b, view.v),
                                  gather3(a, view.omega),
                                  gather3(b, view.omega)};
    p.dist2 = norm2(p.d);
    const auto start = [q, count](int l) -> const Vec3& { return q[l < count ? l : count - 1].history; };
    Vec3T<SimdReal> hist{SimdReal::from([&](int l) { return start(l).x; }), SimdReal::from([&](int l) { return start(l).y; }),
                      SimdReal::from([&](int l) { return start(l).z; })};
    const PairForce<SimdReal> f = touching_pair<true, SimdReal, SimdReal, SimdMask, SimdReal>(fp, p, &hist);
    for (int l = 0; l < count; ++l) {
        const auto get = [l](const Vec3T<SimdReal>& v) { return Vec3{v.x[l], v.y[l], v.z[l]}; };
        to.pairs[to.slot(q[l].a, q[l].own)] = {get(f.force_on_a), get(f.n_cross_ft), f.arm_a[l], f.arm_b[l]};
        if (to.gets_forces(q[l].a)) to.history[q[l].own] = get(hist);
        if (to.gets_forces(q[l].b)) to.history[to.mirror[q[l].own]] = get(hist);
    }
}

/// pairs_in_lanes' loop; with kAllGet every particle is moving and gets forces (no glued body,
/// no ghost, none removed since the rebuild), so the tests of who gets forces fold away.
template <bool kAllGet>
void queue_and_evaluate(const ForceParams& fp, const ParticleView& view, const ContactRows& rows,
                        const PairTargets& to, int64_t begin, int64_t end, std::vector<PendingPair>& queue) {
    // the arrays in locals: the stores below could alias the structs' fields, not these
    const int64_t* const row_start = rows.row_start.data();
    const int32_t* const partner = rows.partner.data();
    const int64_t* const mirror = to.mirror;
    const uint8_t* const active = view.active;
    const uint8_t* const gets = to.gets;
    const Vec3* const x = view.x;
    const Real* const radius = view.radius;
    Vec3* const history = to.history;
    int64_t queued = 0;
    for (int64_t i = begin; i < end; ++i) {
        const int64_t own = to.first_pair[i + 1] - to.first_pair[i], row_end = row_start[i + 1];
        if (static_cast<int64_t>(queue.size()) < queued + own) queue.resize(queued + own + kLanes);
        PendingPair* const pending = queue.data();
        PairShare* share = to.pairs + to.first_pair[i];
        const bool a_gets = kAllGet || gets[i] != 0, a_active = kAllGet || active[i] != 0;
        const Vec3 xi = x[i];
        const Real ri = radius[i];
        for (int64_t k = row_end - own; k < row_end; ++k, ++share) {
            const int64_t j = partner[k], k_mirror = mirror[k];
            const bool b_gets = kAllGet || gets[j] != 0;
            if (!a_gets && !b_gets) continue;
            const bool b_active = kAllGet || active[j] != 0;
            const bool touches = a_active & b_active & !spheres_apart<Real>(norm2(xi - x[j]), ri + radius[j]);
            pending[queued] = {static_cast<int32_t>(i), static_cast<int32_t>(j), k, history[a_gets ? k : k_mirror]};
            queued += touches;
            *share = PairShare{};
            if (a_gets) history[k] = Vec3{};
            if (b_gets) history[k_mirror] = Vec3{};
        }
        if (queued < kLanes) continue;
        int64_t q = 0;
        for (; q + kLanes <= queued; q += kLanes) evaluate_pairs_in_lanes(fp, view, pending + q, kLanes, to);
        for (int64_t r = q; r < queued; ++r) pending[r - q] = pending[r];  // fewer than kLanes
        queued -= q;
    }
    if (queued > 0) evaluate_pairs_in_lanes(fp, view, queue.data(), static_cast<int>(queued), to);
}

}  // namespace

void pairs_in_lanes(const ForceParams& fp, const ParticleView& view, const ContactRows& rows,
                    const PairTargets& to, int64_t begin, int64_t end, std::vector<PendingPair>& queue) {
    if (to.all_get) queue_and_evaluate<true>(fp, view, rows, to, begin, end, queue);
    else queue_and_evaluate<false>(fp, view, rows, to, begin, end, queue);
}

}  // namespace hopper
