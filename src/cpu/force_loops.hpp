#pragma once
#include "model/sim_params.hpp"
#include "physics/particle_forces.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// Contact, wall and gravity forces on every active particle: one loop iteration per particle
/// over its own row (particle_forces), so no two iterations write the same memory and there
/// are no atomics. With `owned`, only particles with owned[i] != 0 (not ghosts) get forces.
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
        if (!p.active[i] || (owned && !owned[i])) continue;
        const RowView row{rows.partner.data(), FS::kFriction ? rows.history.data() : nullptr,
                          rows.row_start[i], 1,
                          static_cast<int32_t>(rows.row_start[i + 1] - rows.row_start[i])};
        const WallHistoryView wall{FS::kFriction ? &p.wall_history[i * kWallSlots] : nullptr, 1};
        const ForceTorque ft = particle_forces<FS>(fp, prm.funnel, baffle_closed, view, i, row, wall);
        p.force[i] = ft.force;
        if constexpr (FS::kFriction) p.torque[i] = ft.torque;
    }
}

}  // namespace hopper
