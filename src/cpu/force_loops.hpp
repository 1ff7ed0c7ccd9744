#pragma once
#include <omp.h>

#include <algorithm>
#include <type_traits>
#include <vector>

#include "cpu/half_list.hpp"
#include "cpu/pair_lanes.hpp"
#include "model/sim_params.hpp"
#include "physics/integration.hpp"
#include "physics/particle_forces.hpp"
#include "physics/particle_step.hpp"
#include "sim/observation.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// The share of one pair that both of its rows read, one cache line: its PairForce held in
/// Real; the row that reads it multiplies its torque's factors in the force scalar.
struct alignas(64) PairShare : PairForce<Real> {};

/// compute_forces' scratch, kept between steps: in double, per thread, its touching pairs
/// waiting for lanes; in the other modes per pair slot (HalfList::pair_slot) the pair's
/// share (zeros while it is open).
struct PairScratch {
    std::vector<PairShare> pairs;
    std::vector<std::vector<PendingPair>> pending;
    std::vector<uint8_t> gets;  ///< per particle, whether it gets forces (PairTargets::gets)
};

/// The pair of entry k of body a's row (partner j > a) into its slot: computed from a's copy
/// of the history, or from b's copy where a gets no forces here (glued, a ghost) and b does.
/// Each copy a row uses is written; an open pair (separated, or a partner gone) stores zeros.
template <class FS>
HOPPER_FORCE_INLINE void pair_into_slot(const ForceParams& fp, const ParticleView& view, int64_t a,
                                        int64_t j, bool a_gets, bool b_gets, Vec3* own, Vec3* mirror,
                                        PairShare& out) {
    // the history in a local: its two copies are stored from registers, and no 16-byte load
    // reads back the three 8-byte stores of the one it was computed in
    Vec3 h = a_gets ? *own : *mirror;
    PairForce<typename FS::ForceReal> f;  // zeros while open
    if (view.active[a] && view.active[j]) pair_force<FS>(fp, view, a, j, &h, f);
    else h = Vec3{};  // a partner is gone: the contact is open
    out = PairShare{f.template as<Real>()};
    if (a_gets) *own = h;
    if (b_gets) *mirror = h;
}

/// Particle i of the store as the kicks and drift see it, in place.
template <class FS>
HOPPER_FORCE_INLINE VerletParticle verlet_particle(ParticleStore& p, int64_t i) {
    return verlet_particle<FS>(p, i, p.position[i], p.velocity[i], FS::kFriction ? &p.omega[i] : nullptr);
}

/// The second half kick of particle i from its stored force and torque.
template <class FS>
HOPPER_FORCE_INLINE void kick_second_half(const SimParams& prm, ParticleStore& p, int64_t i) {
    second_half<FS>(verlet_particle<FS>(p, i), prm.dt);
}

/// Stores particle i's force and torque and, with kKick, gives it the second half kick while
/// its velocity is in cache (for a particle whose velocity no pair still to come reads).
template <class FS, bool kKick>
HOPPER_FORCE_INLINE void store_forces(const SimParams& prm, ParticleStore& p, int64_t i, const ForceTorque& out) {
    p.force[i] = out.force;
    if constexpr (FS::kFriction) p.torque[i] = out.torque;
    if constexpr (kKick) kick_second_half<FS>(prm, p, i);
}

/// Adds particle i's wall terms to its sum of gravity and contacts.
template <class FS>
HOPPER_FORCE_INLINE void add_walls(const ForceParams& fp, const FunnelGeometry& g, bool baffle_closed,
                                   const ParticleView& view, ParticleStore& p, int64_t i, ForceTorque& out) {
    constexpr bool kF = FS::kFriction;
    const WallHistoryView wall{kF ? &p.wall_history[i * kWallSlots] : nullptr, 1};
    // unrolled, each term is its own wall's code: no branching on s, the sum kept in registers
#pragma GCC unroll 4
    for (int s = 0; s < kWallTerms; ++s)
        add<kF, typename FS::StateReal>(out, wall_term<FS>(fp, g, baffle_closed, view, i, wall, s));
}

/// The particles that get forces here: moving ones (a glued one needs none), and with `owned`
/// only those with owned[i] != 0 (not ghosts).
struct ForceTakers {
    const uint8_t* active;
    const uint8_t* owned;
    bool operator()(int64_t i) const { return active[i] == kMovingParticle && (!owned || owned[i]); }
};

/// What the three force loops below share: the scene's parameters, the particles as a view
/// (every CPU store is in id order, so the view needs no ids, body a of a pair is its lower
/// index, and a row sorted by partner lists the partners of lower index first, then its own
/// pairs), and who gets forces.
struct ForceLoop {
    const SimParams& prm;
    ForceParams fp;
    ParticleView view;
    bool baffle_closed;
    ForceTakers gets_forces;
};

/// Every row computes its own entries (without friction a pair costs less than the traffic of
/// sharing it, and rows without a half list have no pairs to share); the kicks after every
/// row's sum, since each row reads its partners' velocities and spins.
template <class FS, bool kKick>
void forces_by_rows(const ForceLoop& L, ParticleStore& p, ContactRows& rows) {
    constexpr bool kF = FS::kFriction;
    using S = typename FS::StateReal;
    const int64_t n = static_cast<int64_t>(p.size());
    const int32_t* partner = rows.partner.data();
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        if (!L.gets_forces(i)) continue;
        const RowView row{partner, kF ? rows.history.data() : nullptr, rows.row_start[i], 1,
                          static_cast<int32_t>(rows.row_start[i + 1] - rows.row_start[i])};
        ForceTorque out = weight<FS>(L.fp, L.view, i);
        for (int32_t e = 0; e < row.count; ++e) add<kF, S>(out, row_contribution<FS>(L.fp, L.view, i, row, e));
        add_walls<FS>(L.fp, L.prm.funnel, L.baffle_closed, L.view, p, i, out);
        store_forces<FS, false>(L.prm, p, i, out);
    }
    if constexpr (kKick) {
#pragma omp parallel for schedule(static)
        for (int64_t i = 0; i < n; ++i)
            if (L.gets_forces(i)) kick_second_half<FS>(L.prm, p, i);
    }
}

/// With friction in double: each pair once (the half list, HalfList::mirror), each thread
/// summing its own block of rows as the pairs go by, kLanes touching pairs at a time
/// (pair_lanes.hpp), from gravity on, writing only its block's sums and history copies.
template <class FS, bool kKick>
void forces_in_lanes(const ForceLoop& L, ParticleStore& p, ContactRows& rows, const HalfList& half,
                     PairScratch& scratch) {
    const int64_t n = static_cast<int64_t>(p.size());
    const int32_t* partner = rows.partner.data();
    const int64_t* row_start = rows.row_start.data();
    scratch.gets.resize(n);
    uint8_t* gets = scratch.gets.data();
    int64_t getting = 0;
#pragma omp parallel for schedule(static) reduction(+ : getting)
    for (int64_t i = 0; i < n; ++i) {
        getting += gets[i] = L.gets_forces(i);
        if (!gets[i]) continue;
        p.force[i] = weight<FS>(L.fp, L.view, i).force;
        p.torque[i] = Vec3{};
    }
    scratch.pending.resize(omp_get_max_threads());
#pragma omp parallel
    {
        const int64_t t = omp_get_thread_num(), threads = omp_get_num_threads();
        const PairTargets to{rows.history.data(), half.mirror.data(), gets, getting == n, p.force.data(),
                             p.torque.data(), n * t / threads, n * (t + 1) / threads};
        // a particle with a pair in another block is kicked after every block's loop: that
        // block's thread reads its velocity and spin
        const auto between_blocks = [&](int64_t i) {
            return threads > 1 && row_start[i] < row_start[i + 1] &&
                   (partner[row_start[i]] < to.begin || partner[row_start[i + 1] - 1] >= to.end);
        };
        const auto finish = [&](int64_t i) {
            if (!gets[i]) return;
            ForceTorque out{p.force[i], p.torque[i]};
            add_walls<FS>(L.fp, L.prm.funnel, L.baffle_closed, L.view, p, i, out);
            if (kKick && !between_blocks(i)) store_forces<FS, kKick>(L.prm, p, i, out);
            else store_forces<FS, false>(L.prm, p, i, out);
        };
        if (to.all_get) sum_block_in_lanes<true>(L.fp, L.view, rows, half, to, scratch.pending[t], finish);
        else sum_block_in_lanes<false>(L.fp, L.view, rows, half, to, scratch.pending[t], finish);
        if (kKick && threads > 1) {
#pragma omp barrier
            for (int64_t i = to.begin; i < to.end; ++i)
                if (gets[i] && between_blocks(i)) kick_second_half<FS>(L.prm, p, i);
        }
    }
}

/// With friction in the other precision modes: each pair once into its slot
/// (HalfList::pair_slot), then each particle sums its row from the slots in partner order.
template <class FS, bool kKick>
void forces_by_pair_slots(const ForceLoop& L, ParticleStore& p, ContactRows& rows, const HalfList& half,
                          PairScratch& scratch) {
    constexpr bool kF = FS::kFriction;
    using S = typename FS::StateReal;
    const int64_t n = static_cast<int64_t>(p.size());
    const int32_t* partner = rows.partner.data();
    const int64_t* row_start = rows.row_start.data();
    const int64_t* mirror = half.mirror.data();
    Vec3* history = rows.history.data();
    scratch.pairs.resize(half.pairs);
    PairShare* pairs = scratch.pairs.data();
    const int32_t* slot = half.pair_slot.data();
    // a torque is its factors' product in the force scalar, as touching_pair's
    const auto torque = [](Real arm, const Vec3& n_cross_ft) {
        using F = typename FS::ForceReal;
        return vec_cast<Real>(F(arm) * vec_cast<F>(n_cross_ft));
    };
    // every pair a row here uses into its slot; a's own pairs are its last entries
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        const bool a_gets = L.gets_forces(i);
        for (int64_t k = half.own_begin(rows, i); k < row_start[i + 1]; ++k) {
            const int64_t j = partner[k];
            const bool b_gets = L.gets_forces(j);
            if (a_gets || b_gets)
                pair_into_slot<FS>(L.fp, L.view, i, j, a_gets, b_gets, &history[k], &history[mirror[k]], pairs[slot[k]]);
        }
    }
    // then each particle's sum in partner order: the pairs it is body b of (the opposite
    // force, b's torque; x - y and x + (-y) round alike), then its own
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        if (!L.gets_forces(i)) continue;
        ForceTorque out = weight<FS>(L.fp, L.view, i);
        const int64_t first = half.own_begin(rows, i);
        for (int64_t k = row_start[i]; k < first; ++k) {
            const PairShare& c = pairs[slot[k]];
            accumulate<kF, S>(out, -c.force_on_a, torque(c.arm_b, c.n_cross_ft));
        }
        for (int64_t k = first; k < row_start[i + 1]; ++k) {
            const PairShare& c = pairs[slot[k]];
            accumulate<kF, S>(out, c.force_on_a, torque(c.arm_a, c.n_cross_ft));
        }
        add_walls<FS>(L.fp, L.prm.funnel, L.baffle_closed, L.view, p, i, out);
        store_forces<FS, kKick>(L.prm, p, i, out);
    }
}

/// Contact, wall and gravity forces on every particle that gets them (ForceTakers), and with
/// kKick the second half kick, by one of the three loops above, chosen once: with friction
/// and a half list each pair is computed once and its history written to the rows that use
/// it (in lanes in double, through pair slots in the other modes), else every row computes
/// its own. Each particle's sum takes gravity, its entries in partner order and its walls:
/// the same contributions in the same order as particle_forces, so the same bits
/// (docs/architecture.md "Deterministic"). No atomics.
template <class FS, bool kKick>
void forces(const SimParams& prm, bool baffle_closed, ParticleStore& p, ContactRows& rows, const HalfList& half,
            PairScratch& scratch, const uint8_t* owned) {
    constexpr bool kF = FS::kFriction;
    const ForceLoop loop{prm,
                         force_params(prm),
                         view_of(p, false),
                         baffle_closed,
                         ForceTakers{p.active.data(), owned}};
    if (!kF || !half.links(rows)) return forces_by_rows<FS, kKick>(loop, p, rows);
    if constexpr (kF) {
        using S = typename FS::StateReal;
        if constexpr (std::is_same_v<S, double> && std::is_same_v<typename FS::ForceReal, double>)
            forces_in_lanes<FS, kKick>(loop, p, rows, half, scratch);
        else
            forces_by_pair_slots<FS, kKick>(loop, p, rows, half, scratch);
    }
}

/// The forces and torques of every moving (owned) particle (forces): what the tests compare.
template <class FS>
void compute_forces(const SimParams& prm, bool baffle_closed, ParticleStore& p, ContactRows& rows,
                    const HalfList& half, PairScratch& scratch, const uint8_t* owned = nullptr) {
    forces<FS, false>(prm, baffle_closed, p, rows, half, scratch, owned);
}

/// A step's second half: the forces (forces) and each particle's second half kick: right
/// after its own sum where its pairs were computed before (the half list), after every sum
/// where each row computes its own pairs (they read the partners' velocities and spins).
template <class FS>
void forces_and_second_kick(const SimParams& prm, bool baffle_closed, ParticleStore& p, ContactRows& rows,
                            const HalfList& half, PairScratch& scratch, const uint8_t* owned = nullptr) {
    forces<FS, true>(prm, baffle_closed, p, rows, half, scratch, owned);
}

/// Opening the baffle: every particle's baffle contact loses its history (drop_baffle_history).
template <class FS>
void drop_baffle_histories(const SimParams& prm, ParticleStore& p) {
    if constexpr (FS::kFriction) {
        const ParticleView view = view_of(p, false);
        for (int64_t i = 0; i < static_cast<int64_t>(p.size()); ++i)
            drop_baffle_history<FS>(prm.funnel, view, i, WallHistoryView{&p.wall_history[i * kWallSlots], 1});
    }
}

/// Velocity Verlet's first half kick and drift of every active particle (with `owned`, only
/// those with owned[i] != 0), counting the exits below the orifice and removing particles
/// below the outlet.
template <class FS>
FirstHalfStep kick_drift(const SimParams& prm, ParticleStore& p, const std::vector<Vec3>& reference,
                         const uint8_t* owned = nullptr) {
    const int64_t n = static_cast<int64_t>(p.size());
    const Real dt = prm.dt;
    int64_t exits = 0;
    Real max_disp2 = 0;
#pragma omp parallel for reduction(+ : exits) reduction(max : max_disp2) schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        if (p.active[i] != kMovingParticle || (owned && !owned[i])) continue;
        const Passage passage = first_half<FS>(verlet_particle<FS>(p, i), dt, {prm.exit_z, prm.removal_z}, p.exited[i]);
        exits += passage.exited_now;
        if (passage.removed) {
            p.active[i] = 0;  // out of the simulation from this step on
            continue;
        }
        max_disp2 = std::max(max_disp2, norm2(p.position[i] - reference[i]));
    }
    return {exits, max_disp2};
}

/// The stage machine's totals over every active (owned) particle: integer sums and maxima, so
/// the thread count never changes a bit.
template <class FS>
Observation observe_particles(const SimParams& prm, const ParticleStore& p, const ContactRows& rows,
                              bool baffle_closed, const uint8_t* owned = nullptr) {
    const int64_t n = static_cast<int64_t>(p.size());
    int64_t active = 0, in_funnel = 0, energy = 0, potential = 0, nonfinite = 0, escaped = 0;
    Real near = 0, top = -1e300, fastest = 0, deepest = 0;
    const Real unit = prm.energy_unit, r_obs = prm.observe_radius;
    const ParticleView view = view_of(p, true);
#pragma omp parallel for reduction(+ : active, in_funnel, energy, potential, nonfinite, escaped) \
    reduction(max : near, top, fastest, deepest) schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        if (p.active[i] != kMovingParticle || (owned && !owned[i])) continue;
        ++active;
        if (!p.exited[i]) ++in_funnel;
        const Vec3 w = FS::kFriction ? p.omega[i] : Vec3{};
        const ParticleObservation po = observe_particle(
            prm.funnel, p.position[i], p.velocity[i], w, p.radius[i], p.mass[i], unit, r_obs, prm.gravity);
        if (po.nonfinite) {
            ++nonfinite;
            continue;
        }
        energy += po.kinetic_energy;
        potential += po.potential_energy;
        escaped += po.escaped;
        fastest = std::max(fastest, po.speed);
        near = std::max(near, po.speed_near_orifice);
        top = std::max(top, po.height);
        if (rows.rows() == p.size()) {
            const RowView row{rows.partner.data(), nullptr, rows.row_start[i], 1,
                              static_cast<int32_t>(rows.row_start[i + 1] - rows.row_start[i])};
            deepest = std::max(deepest, max_overlap_ratio<FS>(prm.funnel, baffle_closed, view, i, row));
        }
    }
    Observation o;
    o.active = active;
    o.in_funnel = in_funnel;
    o.kinetic_energy = energy;
    o.potential_energy = potential;
    o.max_speed_near_orifice = near;
    o.max_height = top;
    o.max_overlap = deepest;
    o.max_speed = fastest;
    o.nonfinite = nonfinite;
    o.escaped = escaped;
    return o;
}

}  // namespace hopper
