#pragma once
#include <algorithm>
#include <vector>

#include "model/sim_params.hpp"
#include "physics/integration.hpp"
#include "physics/particle_forces.hpp"
#include "sim/local_state.hpp"
#include "sim/observation.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// Contact, wall and gravity forces on every moving particle (a glued one needs none): one
/// loop iteration per particle over its own row (particle_forces), so no two iterations write
/// the same memory and there are no atomics. With `owned`, only particles with owned[i] != 0 (not ghosts) get forces.
template <class FS>
void compute_forces(const SimParams& prm, bool baffle_closed, ParticleStore& p, ContactRows& rows,
                    const uint8_t* owned = nullptr) {
    const int64_t n = static_cast<int64_t>(p.size());
    const ParticleView view{p.position.data(), p.velocity.data(),
                            FS::kFriction ? p.omega.data() : nullptr, p.radius.data(),
                            p.mass.data(), p.active.data(), p.id.data()};
    const ForceParams fp = force_params(prm);
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        if (p.active[i] != kMovingParticle || (owned && !owned[i])) continue;
        const RowView row{rows.partner.data(), FS::kFriction ? rows.history.data() : nullptr,
                          rows.row_start[i], 1,
                          static_cast<int32_t>(rows.row_start[i + 1] - rows.row_start[i])};
        const WallHistoryView wall{FS::kFriction ? &p.wall_history[i * kWallSlots] : nullptr, 1};
        const ForceTorque ft = particle_forces<FS>(fp, prm.funnel, baffle_closed, view, i, row, wall);
        p.force[i] = ft.force;
        if constexpr (FS::kFriction) p.torque[i] = ft.torque;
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
        const Real inv_m = 1 / p.mass[i];
        half_kick<typename FS::StateReal>(p.velocity[i], p.force[i], inv_m, dt);
        if constexpr (FS::kFriction)
            half_kick<typename FS::StateReal>(p.omega[i], p.torque[i], 1 / sphere_inertia(p.mass[i], p.radius[i]), dt);
        drift<typename FS::StateReal>(p.position[i], p.velocity[i], dt);
        const Real z = p.position[i].z;
        if (!p.exited[i] && z < prm.exit_z) {
            p.exited[i] = 1;
            ++exits;
        }
        if (z < prm.removal_z) {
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
        half_kick<typename FS::StateReal>(p.velocity[i], p.force[i], 1 / p.mass[i], prm.dt);
        if constexpr (FS::kFriction)
            half_kick<typename FS::StateReal>(p.omega[i], p.torque[i], 1 / sphere_inertia(p.mass[i], p.radius[i]), prm.dt);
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
