#include "cpu/pair_lanes.hpp"

#include "cpu/lane_loads.hpp"

namespace hopper {

namespace {

/// The contacts of pairs q[0..count) (count <= kLanes), one per lane; spare lanes repeat the
/// last pair. `hist` gets the histories.
HOPPER_FORCE_INLINE PairForce<SimdReal> contacts_in_lanes(const ForceParams& fp, const ParticleView& view,
                                                          const PendingPair* q, int count, Vec3T<SimdReal>& hist) {
    int64_t a[kLanes], b[kLanes];
    for (int l = 0; l < kLanes; ++l) {
        const PendingPair& pair = q[l < count ? l : count - 1];
        a[l] = pair.a;
        b[l] = pair.b;
    }
    // a mask from a comparison in vector registers (one stored lane by lane would stall)
    const auto glued = [&view](const int64_t* i) {
        return SimdReal::from([&](int l) { return static_cast<double>(view.active[i[l]]); }) == SimdReal(kFixedParticle);
    };
    PairBodies<SimdReal, SimdMask> p{gather_lanes(a, view.position) - gather_lanes(b, view.position),
                                     SimdReal{},
                                     gather_lanes(a, view.radius),
                                     gather_lanes(b, view.radius),
                                     gather_lanes(a, view.mass),
                                     gather_lanes(b, view.mass),
                                     glued(a),
                                     glued(b),
                                     gather_lanes(a, view.velocity) - gather_lanes(b, view.velocity),
                                     gather_lanes(a, view.omega),
                                     gather_lanes(b, view.omega)};
    p.dist2 = norm2(p.d);
    const auto start = [q, count](int l) -> const Vec3& { return q[l < count ? l : count - 1].history; };
    hist = {SimdReal::from([&](int l) { return start(l).x; }), SimdReal::from([&](int l) { return start(l).y; }),
            SimdReal::from([&](int l) { return start(l).z; })};
    return touching_pair<true, SimdReal, SimdReal, SimdMask, SimdReal>(fp, p, &hist);
}

}  // namespace

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default"), noinline))
#endif
void add_pairs_in_lanes(const ForceParams& fp, const ParticleView& view, const PendingPair* q, int count,
                        const PairTargets& to) {
    Vec3T<SimdReal> hist;
    const PairForce<SimdReal> f = contacts_in_lanes(fp, view, q, count, hist);
    // b's share is the opposite force (x + (-y) rounds as x - y) and its own torque
    const Vec3T<SimdReal> force_on_b = -f.force_on_a, torque_on_a = f.torque_on_a(), torque_on_b = f.torque_on_b();
    // body a's sum stays in registers while the lanes' pairs are of its row (b > a is never
    // the a held, so b's sums are read and written in memory)
    int64_t a = -1;
    bool a_gets = false;
    ForceTorque sum_a{};
    const auto store_a = [&] {
        if (!a_gets) return;
        to.force[a] = sum_a.force;
        to.torque[a] = sum_a.torque;
    };
    for (int l = 0; l < count; ++l) {
        if (q[l].a != a) {
            store_a();
            a = q[l].a;
            a_gets = to.writes(a);
            if (a_gets) sum_a = {to.force[a], to.torque[a]};
        }
        const int64_t b = q[l].b;
        const Vec3 h = lane_of(hist, l);
        if (a_gets) {
            sum_a.force = sum_a.force + lane_of(f.force_on_a, l);
            sum_a.torque = sum_a.torque + lane_of(torque_on_a, l);
            to.history[q[l].own] = h;
        }
        if (to.writes(b)) {
            to.force[b] = to.force[b] + lane_of(force_on_b, l);
            to.torque[b] = to.torque[b] + lane_of(torque_on_b, l);
            to.history[to.mirror[q[l].own]] = h;
        }
    }
    store_a();
}

}  // namespace hopper
