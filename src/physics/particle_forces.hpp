#pragma once
#include <cstdint>

#include "core/host_device.hpp"
#include "physics/hertz_mindlin.hpp"
#include "physics/walls.hpp"

namespace hopper {

/// Read-only particle fields as plain pointers (both backends' stores are SoA). `omega` is null
/// without friction. `id` may be null where indices follow particle id (then comparing indices
/// compares ids); a store in another order (ghosts, cell order) passes its ids.
struct ParticleView {
    const Vec3* x;
    const Vec3* v;
    const Vec3* omega;
    const Real* radius;
    const Real* mass;
    const uint8_t* active;
    const int64_t* id;

    /// Canonical orientation of a pair: the lower id is body a.
    HOPPER_HD bool first_of_pair(int64_t i, int64_t j) const { return id ? id[i] < id[j] : i < j; }
};

/// One particle's contact row: entry e is at begin + e * stride (CSR rows on the CPU, column-
/// major padded rows on the GPU), sorted by partner id; `history` is null without friction.
struct RowView {
    const int32_t* partner;
    Vec3* history;
    int64_t begin;
    int64_t stride;
    int32_t count;
};

/// A particle's wall-history slots: slot s at base[s * stride] (null without friction).
struct WallHistoryView {
    Vec3* base;
    int64_t stride;
    HOPPER_HD Vec3* slot(int s) const { return base ? base + s * stride : nullptr; }
};

/// Material, time step and gravity shared by all particles of a scene.
struct ForceParams {
    PairMaterial particle_particle;
    PairMaterial particle_wall;
    Vec3 gravity;
    Real dt;
};

struct ForceTorque {
    Vec3 force;
    Vec3 torque;
};

/// Adds one particle-wall contact. Walls are spheres of infinite radius and mass (physics.md 5):
/// R* = R, m* = m, the wall at rest; `history` is the particle's own slot for this wall and is
/// zeroed when the contact is open.
template <bool kFriction>
HOPPER_HD inline void add_wall_contact(const PairMaterial& mat, const WallContact& c, Real radius,
                                       Real mass, Vec3 velocity, Vec3 omega, Vec3* history,
                                       Real dt, ForceTorque& out) {
    if (!c.touching) {
        if constexpr (kFriction) *history = Vec3{};
        return;
    }
    const Real dn = radius - c.distance;
    const Real arm = radius - dn / 2;
    const Vec3 arm_omega = kFriction ? arm * omega : Vec3{};
    const ContactForce cf =
        hertz_mindlin<kFriction>(mat, radius, mass, c.normal, dn, velocity, arm_omega, history, dt);
    out.force += cf.normal * c.normal + cf.tangential;
    if constexpr (kFriction) out.torque += contact_torque(arm, c.normal, cf.tangential);
}

/// Total force and torque on active particle i: gravity, then its contacts in partner-id
/// order, then the cylinder, the bottom face or rim, and the baffle while it is closed. Each
/// pair is evaluated in canonical orientation (lower id = body a), so the two rows that hold a
/// pair compute bit-identical forces and histories (design.md "Deterministic"). Histories of
/// open contacts are reset here. The CPU loop and the CUDA kernel both call this.
template <class FS>
HOPPER_HD inline ForceTorque particle_forces(const ForceParams& prm, const FunnelGeometry& g,
                                             bool baffle_closed, const ParticleView& p,
                                             int64_t i, const RowView& row,
                                             const WallHistoryView& wall) {
    constexpr bool kF = FS::kFriction;
    const Vec3* x = p.x;
    const Vec3* v = p.v;
    const Vec3* w = p.omega;
    const Real* r = p.radius;
    const Real* m = p.mass;
    ForceTorque out{m[i] * prm.gravity, Vec3{}};
    for (int32_t e = 0; e < row.count; ++e) {
        const int64_t k = row.begin + e * row.stride;
        const int64_t j = row.partner[k];
        Vec3* hist = kF ? &row.history[k] : nullptr;
        if (!p.active[j]) {
            if constexpr (kF) *hist = Vec3{};
            continue;
        }
        const bool i_is_a = p.first_of_pair(i, j);
        const int64_t a = i_is_a ? i : j, b = i_is_a ? j : i;
        const Vec3 d = x[a] - x[b];
        const Real sum_r = r[a] + r[b];
        const Real dist2 = norm2(d);
        if (dist2 >= sum_r * sum_r) {
            if constexpr (kF) *hist = Vec3{};  // separated: history resets
            continue;
        }
        const Real dist = sqrt(dist2);
        const Vec3 nrm = (1 / dist) * d;
        const Real dn = sum_r - dist;
        const Real ca = r[a] - dn / 2, cb = r[b] - dn / 2;
        const Real r_star = r[a] * r[b] / sum_r;
        const Real m_star = m[a] * m[b] / (m[a] + m[b]);
        const Vec3 arm_omega = kF ? ca * w[a] + cb * w[b] : Vec3{};
        const ContactForce cf = hertz_mindlin<kF>(prm.particle_particle, r_star, m_star, nrm, dn,
                                                  v[a] - v[b], arm_omega, hist, prm.dt);
        const Vec3 f_on_a = cf.normal * nrm + cf.tangential;
        if (i_is_a) out.force += f_on_a;
        else out.force -= f_on_a;
        if constexpr (kF) out.torque += contact_torque(i_is_a ? ca : cb, nrm, cf.tangential);
    }
    const Vec3 xi = x[i], vi = v[i];
    const Vec3 wi = kF ? w[i] : Vec3{};
    const Real ri = r[i], mi = m[i];
    const PairMaterial& pw = prm.particle_wall;
    add_wall_contact<kF>(pw, cylinder_contact(g, xi, ri), ri, mi, vi, wi, wall.slot(kWallCylinder),
                         prm.dt, out);
    // bottom face or, off the face on the orifice side, the rim edge (one surface, one slot)
    WallContact bottom = FS::kCone ? cone_contact(g, xi, ri) : flat_bottom_contact(g, xi, ri);
    if (!bottom.touching) bottom = rim_contact(g, xi, ri);
    add_wall_contact<kF>(pw, bottom, ri, mi, vi, wi, wall.slot(kWallBottom), prm.dt, out);
    if (baffle_closed)
        add_wall_contact<kF>(pw, baffle_contact(g, xi, ri), ri, mi, vi, wi,
                             wall.slot(kWallBaffle), prm.dt, out);
    return out;
}

}  // namespace hopper
