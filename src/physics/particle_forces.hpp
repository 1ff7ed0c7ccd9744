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

/// One contact's share of a particle's force and torque; nothing to add unless `touching`.
struct Contribution {
    Vec3 force{};
    Vec3 torque{};
    bool touching = false;
};

/// The lanes that evaluate one particle's contacts together. The CPU uses a single lane; the
/// GPU kernel passes a group of G lanes of one warp (cuda/warp_lanes.hpp) whose `from` reads
/// another lane's contribution.
struct SingleLane {
    HOPPER_HD int size() const { return 1; }
    HOPPER_HD int rank() const { return 0; }
    HOPPER_HD Contribution from(const Contribution& mine, int) const { return mine; }
};

template <bool kFriction>
HOPPER_HD inline void add(ForceTorque& out, const Contribution& c) {
    if (!c.touching) return;
    out.force += c.force;
    if constexpr (kFriction) out.torque += c.torque;
}

/// One particle-wall contact. Walls are spheres of infinite radius and mass (physics.md 5):
/// R* = R, m* = m, the wall at rest; `history` is the particle's own slot for this wall and is
/// zeroed when the contact is open.
template <bool kFriction>
HOPPER_HD inline Contribution wall_contribution(const PairMaterial& mat, const WallContact& c,
                                                Real radius, Real mass, Vec3 velocity,
                                                Vec3 omega, Vec3* history, Real dt) {
    Contribution out;
    if (!c.touching) {
        if constexpr (kFriction) *history = Vec3{};
        return out;
    }
    const Real dn = radius - c.distance;
    const Real arm = radius - dn / 2;
    const Vec3 arm_omega = kFriction ? arm * omega : Vec3{};
    const ContactForce cf =
        hertz_mindlin<kFriction>(mat, radius, mass, c.normal, dn, velocity, arm_omega, history, dt);
    out.force = cf.normal * c.normal + cf.tangential;
    if constexpr (kFriction) out.torque = contact_torque(arm, c.normal, cf.tangential);
    out.touching = true;
    return out;
}

/// Entry e of particle i's row: the pair in canonical orientation (lower id = body a), so the
/// two rows that hold a pair compute bit-identical forces and histories (design.md
/// "Deterministic"); the force and torque returned are those on i. The history of an open
/// contact (partner gone or separated) is reset.
template <class FS>
HOPPER_HD inline Contribution row_contribution(const ForceParams& prm, const ParticleView& p,
                                               int64_t i, const RowView& row, int32_t e) {
    constexpr bool kF = FS::kFriction;
    const Vec3* x = p.x;
    const Real* r = p.radius;
    const Real* m = p.mass;
    const int64_t k = row.begin + e * row.stride;
    const int64_t j = row.partner[k];
    Vec3* hist = kF ? &row.history[k] : nullptr;
    Contribution out;
    if (!p.active[j]) {
        if constexpr (kF) *hist = Vec3{};
        return out;
    }
    const bool i_is_a = p.first_of_pair(i, j);
    const int64_t a = i_is_a ? i : j, b = i_is_a ? j : i;
    const Vec3 d = x[a] - x[b];
    const Real sum_r = r[a] + r[b];
    const Real dist2 = norm2(d);
    if (dist2 >= sum_r * sum_r) {
        if constexpr (kF) *hist = Vec3{};  // separated: history resets
        return out;
    }
    const Real dist = sqrt(dist2);
    const Vec3 nrm = (1 / dist) * d;
    const Real dn = sum_r - dist;
    const Real ca = r[a] - dn / 2, cb = r[b] - dn / 2;
    const Real r_star = r[a] * r[b] / sum_r;
    const Real m_star = m[a] * m[b] / (m[a] + m[b]);
    const Vec3 arm_omega = kF ? ca * p.omega[a] + cb * p.omega[b] : Vec3{};
    const ContactForce cf = hertz_mindlin<kF>(prm.particle_particle, r_star, m_star, nrm, dn,
                                              p.v[a] - p.v[b], arm_omega, hist, prm.dt);
    const Vec3 f_on_a = cf.normal * nrm + cf.tangential;
    out.force = i_is_a ? f_on_a : -f_on_a;  // x - y and x + (-y) round alike
    if constexpr (kF) out.torque = contact_torque(i_is_a ? ca : cb, nrm, cf.tangential);
    out.touching = true;
    return out;
}

/// The walls a particle may touch, in the order their forces are summed.
enum WallTerm : int { kTermCylinder, kTermBottom, kTermBaffle, kWallTerms };

/// Wall term s of particle i: the cylinder; the bottom face or, off the face on the orifice
/// side, the rim edge (one surface, one history slot); the baffle while it is closed.
template <class FS>
HOPPER_HD inline Contribution wall_term(const ForceParams& prm, const FunnelGeometry& g,
                                        bool baffle_closed, const ParticleView& p, int64_t i,
                                        const WallHistoryView& wall, int s) {
    constexpr bool kF = FS::kFriction;
    const Vec3 xi = p.x[i], vi = p.v[i];
    const Vec3 wi = kF ? p.omega[i] : Vec3{};
    const Real ri = p.radius[i], mi = p.mass[i];
    const PairMaterial& pw = prm.particle_wall;
    if (s == kTermCylinder)
        return wall_contribution<kF>(pw, cylinder_contact(g, xi, ri), ri, mi, vi, wi,
                                     wall.slot(kWallCylinder), prm.dt);
    if (s == kTermBottom) {
        WallContact bottom = FS::kCone ? cone_contact(g, xi, ri) : flat_bottom_contact(g, xi, ri);
        if (!bottom.touching) bottom = rim_contact(g, xi, ri);
        return wall_contribution<kF>(pw, bottom, ri, mi, vi, wi, wall.slot(kWallBottom), prm.dt);
    }
    if (!baffle_closed) return Contribution{};
    return wall_contribution<kF>(pw, baffle_contact(g, xi, ri), ri, mi, vi, wi,
                                 wall.slot(kWallBaffle), prm.dt);
}

/// The largest overlap of active particle i with a listed partner or a wall, over its radius
/// (the watchdog's measure of a contact gone too deep; the same contacts particle_forces sums).
template <class FS>
HOPPER_HD inline Real max_overlap_ratio(const FunnelGeometry& g, bool baffle_closed,
                                        const ParticleView& p, int64_t i, const RowView& row) {
    const Vec3 xi = p.x[i];
    const Real ri = p.radius[i];
    Real worst = 0;
    for (int32_t e = 0; e < row.count; ++e) {
        const int64_t j = row.partner[row.begin + e * row.stride];
        if (!p.active[j]) continue;
        const Real dn = ri + p.radius[j] - sqrt(norm2(p.x[j] - xi));
        if (dn > 0) worst = fmax(worst, dn / fmin(ri, p.radius[j]));
    }
    WallContact walls[kWallTerms] = {cylinder_contact(g, xi, ri),
                                     FS::kCone ? cone_contact(g, xi, ri) : flat_bottom_contact(g, xi, ri),
                                     baffle_closed ? baffle_contact(g, xi, ri) : WallContact{}};
    if (!walls[kTermBottom].touching) walls[kTermBottom] = rim_contact(g, xi, ri);
    for (const WallContact& c : walls)
        if (c.touching) worst = fmax(worst, (ri - c.distance) / ri);
    return worst;
}

/// Total force and torque on active particle i: gravity, then its contacts in partner-id
/// order, then the wall terms in WallTerm order. Histories of open contacts are reset here.
/// The lanes share the evaluations (lane l takes entries l, l + G, ...) but the sum is taken
/// in this fixed order whatever G is, so one lane (the CPU loop) and a warp group (the CUDA
/// kernel) give the same bits; the result is complete on lane 0.
template <class FS, class Lanes = SingleLane>
HOPPER_HD inline ForceTorque particle_forces(const ForceParams& prm, const FunnelGeometry& g,
                                             bool baffle_closed, const ParticleView& p,
                                             int64_t i, const RowView& row,
                                             const WallHistoryView& wall,
                                             const Lanes& lanes = Lanes{}) {
    constexpr bool kF = FS::kFriction;
    const int G = lanes.size(), lane = lanes.rank();
    ForceTorque out{p.mass[i] * prm.gravity, Vec3{}};
    for (int32_t e0 = 0; e0 < row.count; e0 += G) {
        const int32_t e = e0 + lane;
        const Contribution mine = e < row.count ? row_contribution<FS>(prm, p, i, row, e) : Contribution{};
        for (int k = 0; k < G && e0 + k < row.count; ++k) add<kF>(out, lanes.from(mine, k));
    }
    for (int s0 = 0; s0 < kWallTerms; s0 += G) {
        const int s = s0 + lane;
        const Contribution mine = s < kWallTerms ? wall_term<FS>(prm, g, baffle_closed, p, i, wall, s) : Contribution{};
        for (int k = 0; k < G && s0 + k < kWallTerms; ++k) add<kF>(out, lanes.from(mine, k));
    }
    return out;
}

}  // namespace hopper
