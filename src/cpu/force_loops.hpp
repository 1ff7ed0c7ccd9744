#pragma once
#include "model/sim_params.hpp"
#include "physics/hertz_mindlin.hpp"
#include "physics/walls.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// Adds one particle-wall contact to (force, torque) of a particle. Walls are spheres of
/// infinite radius and mass (physics.md 5): R* = R, m* = m, the wall at rest; `history` is the
/// particle's own slot for this wall and is zeroed when the contact is open.
template <class FS>
inline void add_wall_contact(const PairMaterial& mat, const WallContact& c, Real radius,
                             Real mass, Vec3 velocity, Vec3 omega, Vec3* history, Real dt,
                             Vec3& force, Vec3& torque) {
    if (!c.touching) {
        if constexpr (FS::kFriction) *history = Vec3{};
        return;
    }
    const Real dn = radius - c.distance;
    const Real arm = radius - dn / 2;
    const Vec3 arm_omega = FS::kFriction ? arm * omega : Vec3{};
    const ContactForce cf =
        hertz_mindlin<FS::kFriction>(mat, radius, mass, c.normal, dn, velocity, arm_omega, history, dt);
    force += cf.normal * c.normal + cf.tangential;
    if constexpr (FS::kFriction) torque += contact_torque(arm, c.normal, cf.tangential);
}

/// Contact, wall and gravity forces on every active particle (one loop iteration per particle
/// over its own row, so no two iterations write the same memory and there are no atomics).
/// Each pair is evaluated in canonical orientation (lower id = body a), so the two rows that
/// hold a pair compute bit-identical forces and histories (design.md "Deterministic").
template <class FS>
void compute_forces(const SimParams& prm, bool baffle_closed, ParticleStore& p, ContactRows& rows) {
    const int64_t n = static_cast<int64_t>(p.size());
    const Vec3* x = p.position.data();
    const Vec3* v = p.velocity.data();
    const Vec3* w = FS::kFriction ? p.omega.data() : nullptr;
    const Real* r = p.radius.data();
    const Real* m = p.mass.data();
    const int64_t* id = p.id.data();
    const uint8_t* active = p.active.data();
    const Real dt = prm.dt;
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
        if (!active[i]) continue;
        Vec3 force = m[i] * prm.gravity;
        Vec3 torque{};
        for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k) {
            const int64_t j = rows.partner[k];
            Vec3* hist = FS::kFriction ? &rows.history[k] : nullptr;
            if (!active[j]) {
                if constexpr (FS::kFriction) *hist = Vec3{};
                continue;
            }
            const bool i_is_a = id[i] < id[j];
            const int64_t a = i_is_a ? i : j, b = i_is_a ? j : i;
            const Vec3 d = x[a] - x[b];
            const Real sum_r = r[a] + r[b];
            const Real dist2 = norm2(d);
            if (dist2 >= sum_r * sum_r) {
                if constexpr (FS::kFriction) *hist = Vec3{};  // separated: history resets
                continue;
            }
            const Real dist = sqrt(dist2);
            const Vec3 nrm = (1 / dist) * d;
            const Real dn = sum_r - dist;
            const Real ca = r[a] - dn / 2, cb = r[b] - dn / 2;
            const Real r_star = r[a] * r[b] / sum_r;
            const Real m_star = m[a] * m[b] / (m[a] + m[b]);
            const Vec3 arm_omega = FS::kFriction ? ca * w[a] + cb * w[b] : Vec3{};
            const ContactForce cf = hertz_mindlin<FS::kFriction>(
                prm.particle_particle, r_star, m_star, nrm, dn, v[a] - v[b], arm_omega, hist, dt);
            const Vec3 f_on_a = cf.normal * nrm + cf.tangential;
            if (i_is_a) force += f_on_a;
            else force -= f_on_a;
            if constexpr (FS::kFriction) torque += contact_torque(i_is_a ? ca : cb, nrm, cf.tangential);
        }
        const Vec3 wi = FS::kFriction ? w[i] : Vec3{};
        Vec3* wall_hist = FS::kFriction ? &p.wall_history[i * kWallSlots] : nullptr;
        const FunnelGeometry& g = prm.funnel;
        const PairMaterial& pw = prm.particle_wall;
        auto slot = [&](int s) { return FS::kFriction ? wall_hist + s : nullptr; };
        add_wall_contact<FS>(pw, cylinder_contact(g, x[i], r[i]), r[i], m[i], v[i], wi,
                             slot(kWallCylinder), dt, force, torque);
        // bottom face or, off the face on the orifice side, the rim edge (one surface, one slot)
        WallContact bottom = FS::kCone ? cone_contact(g, x[i], r[i]) : flat_bottom_contact(g, x[i], r[i]);
        if (!bottom.touching) bottom = rim_contact(g, x[i], r[i]);
        add_wall_contact<FS>(pw, bottom, r[i], m[i], v[i], wi, slot(kWallBottom), dt, force, torque);
        if (baffle_closed)
            add_wall_contact<FS>(pw, baffle_contact(g, x[i], r[i]), r[i], m[i], v[i], wi,
                                 slot(kWallBaffle), dt, force, torque);
        p.force[i] = force;
        if constexpr (FS::kFriction) p.torque[i] = torque;
    }
}

}  // namespace hopper
