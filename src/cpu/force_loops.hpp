#pragma once
#include <algorithm>
#include <vector>

#include "model/sim_params.hpp"
#include "physics/integration.hpp"
#include "physics/particle_forces.hpp"
#include "physics/particle_step.hpp"
#include "sim/observation.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// compute_forces' scratch, kept between steps: per pair slot (ContactRows::pair_slot), the
/// pair's contribution (zeros while it is open).
struct PairScratch {
    std::vector<PairContribution> pairs;
};

/// Contact, wall and gravity forces on every moving particle (a glued one needs none). With
/// friction each pair is computed once, by its body a (the lower index) into its slot of the half list
/// (ContactRows::pair_slot), and its history copied to the partner's row; then each particle
/// sums gravity, its entries in partner order (each from its pair's slot) and its walls: the
/// same contributions in the same order as particle_forces, so the same bits
/// (docs/architecture.md "Deterministic"). An entry whose body a gets no forces here (glued,
/// removed, a ghost) or has no slot, and every entry without friction, is computed in the
/// second loop by its own row. Each loop
/// iteration writes only its own particle's entries and slots and the mirrors of the pairs it
/// owns: no atomics. With `owned`, only particles with owned[i] != 0 (not ghosts) get forces.
template <class FS>
void compute_forces(const SimParams& prm, bool baffle_closed, ParticleStore& p, ContactRows& rows,
                    PairScratch& scratch, const uint8_t* owned = nullptr) {
    constexpr bool kF = FS::kFriction;
    using S = typename FS::StateReal;
    const int64_t n = static_cast<int64_t>(p.size());
    // every CPU store is in id order (ParticleStore, LocalState), so index order is id order:
    // the view needs no ids, body a of a pair is its lower index, and a row sorted by partner
    // lists the partners of lower index (i is b) first
    const ParticleView view{p.position.data(), p.velocity.data(), kF ? p.omega.data() : nullptr,
                            p.radius.data(), p.mass.data(), p.active.data(), nullptr};
    const ForceParams fp = force_params(prm);
    // without friction a pair costs less than the traffic of sharing it: each row computes its own
    const bool halved = FS::kFriction && rows.pair_slot.size() == rows.partner.size();
    const int32_t* partner = rows.partner.data();
    const int32_t* slot = halved ? rows.pair_slot.data() : nullptr;
    const int64_t* mirror = halved ? rows.mirror.data() : nullptr;
    PairContribution* pairs = nullptr;
    if (halved) {
        scratch.pairs.resize(rows.pairs);
        pairs = scratch.pairs.data();
    }
    const auto gets_forces = [&](int64_t i) {
        return p.active[i] == kMovingParticle && (!owned || owned[i]);
    };
    // the pairs whose body a gets forces, each into its slot
    if (halved) {
#pragma omp parallel for schedule(static)
        for (int64_t i = 0; i < n; ++i) {
            if (!gets_forces(i)) continue;
            const int64_t end = rows.row_start[i + 1];
            int64_t k = end;  // the first entry with a partner above i
            while (k > rows.row_start[i] && partner[k - 1] > i) --k;
            for (; k < end; ++k) {
                const int64_t j = partner[k];
                const int32_t at = slot[k];
                Vec3* hist = kF ? &rows.history[k] : nullptr;
                if (!p.active[j]) {  // the partner is gone: the contact is open
                    if constexpr (kF) *hist = Vec3{};
                    pairs[at] = PairContribution{};
                    continue;
                }
                pairs[at] = pair_contribution<FS>(fp, view, i, j, hist);  // zeros when open
                if constexpr (kF)  // the partner's copy of the history, where its row is used
                    if (mirror[k] >= 0 && gets_forces(j)) rows.history[mirror[k]] = *hist;
            }
        }
    }
    // each particle's sum, in partner order
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        if (!gets_forces(i)) continue;
        ForceTorque out = weight<FS>(fp, view, i);
        for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k) {
            const int64_t j = partner[k];
            const bool i_is_a = i < j;
            if (halved && slot[k] >= 0 && (i_is_a || gets_forces(j))) {
                const PairContribution& c = pairs[slot[k]];  // open: zeros, added as they are
                accumulate<kF, S>(out, i_is_a ? c.force_on_a : -c.force_on_a,
                                  i_is_a ? c.torque_on_a : c.torque_on_b);
                continue;
            }
            // row_contribution's work on this row, written out: called through a RowView the
            // frictionless loop, which takes this path for every entry, ran 7 % slower
            Vec3* hist = kF ? &rows.history[k] : nullptr;
            if (!p.active[j]) {
                if constexpr (kF) *hist = Vec3{};
                continue;
            }
            add<kF, S>(out, pair_contribution<FS>(fp, view, i_is_a ? i : j, i_is_a ? j : i, hist).on(i_is_a));
        }
        const WallHistoryView wall{kF ? &p.wall_history[i * kWallSlots] : nullptr, 1};
        for (int s = 0; s < kWallTerms; ++s)
            add<kF, S>(out, wall_term<FS>(fp, prm.funnel, baffle_closed, view, i, wall, s));
        p.force[i] = out.force;
        if constexpr (kF) p.torque[i] = out.torque;
    }
}

/// Opening the baffle: every particle's baffle contact loses its history (drop_baffle_history).
template <class FS>
void drop_baffle_histories(const SimParams& prm, ParticleStore& p) {
    if constexpr (FS::kFriction) {
        const ParticleView view{p.position.data(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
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
        const Passage passage =
            first_half<FS>(p.position[i], p.velocity[i], FS::kFriction ? &p.omega[i] : nullptr,
                           p.force[i], FS::kFriction ? p.torque[i] : Vec3{}, p.mass[i], p.radius[i],
                           dt, p.exited[i], prm.exit_z, prm.removal_z);
        exits += passage.exited_now;
        if (passage.removed) {
            p.active[i] = 0;  // out of the simulation from this step on
            continue;
        }
        max_disp2 = std::max(max_disp2, norm2(p.position[i] - reference[i]));
    }
    return {exits, max_disp2};
}

/// The second half kick of every active (owned) particle.
template <class FS>
void second_kick(const SimParams& prm, ParticleStore& p, const uint8_t* owned = nullptr) {
    const int64_t n = static_cast<int64_t>(p.size());
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        if (p.active[i] != kMovingParticle || (owned && !owned[i])) continue;
        second_half<FS>(p.velocity[i], FS::kFriction ? &p.omega[i] : nullptr, p.force[i],
                        FS::kFriction ? p.torque[i] : Vec3{}, p.mass[i], p.radius[i], prm.dt);
    }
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
    const ParticleView view{p.position.data(), p.velocity.data(),
                            FS::kFriction ? p.omega.data() : nullptr, p.radius.data(),
                            p.mass.data(), p.active.data(), p.id.data()};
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
