#pragma once
#include <cstdint>

#include "core/host_device.hpp"
#include "physics/hertz_mindlin.hpp"
#include "physics/particle_view.hpp"
#include "physics/walls.hpp"

namespace hopper {

/// Values of a particle's `active` byte (the CPU store's, the GPU's state byte) that both
/// backends share: 0 is a particle gone, kMovingParticle one integrated, kFixedParticle a
/// glued sphere of a rough floor (present in contacts, never integrated, a body of infinite
/// mass). The GPU uses other values for its own states (cuda/device_layout.hpp).
constexpr uint8_t kMovingParticle = 1;
constexpr uint8_t kFixedParticle = 4;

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

/// Adds a force and torque to the sum in scalar S (the precision mode's state scalar; both are
/// stored in double and hold S values). Adding zeros leaves the sum's bits as they are: a sum
/// starts at the weight and +0 and never holds -0 (x + y rounds to +0 when it is zero, unless
/// both are -0), so a loop may add an open contact's zeros instead of branching on it.
template <bool kFriction, class S = Real>
HOPPER_HD inline void accumulate(ForceTorque& out, const Vec3& force, const Vec3& torque) {
    out.force = vec_cast<Real>(vec_cast<S>(out.force) + vec_cast<S>(force));
    if constexpr (kFriction) out.torque = vec_cast<Real>(vec_cast<S>(out.torque) + vec_cast<S>(torque));
}

/// Adds a contribution to the sum (nothing unless it touches).
template <bool kFriction, class S = Real>
HOPPER_HD inline void add(ForceTorque& out, const Contribution& c) {
    if (c.touching) accumulate<kFriction, S>(out, c.force, c.torque);
}

/// One particle-wall contact. Walls are spheres of infinite radius and mass (docs/model.md §5):
/// R* = R, m* = m, the wall at rest; `history` is the particle's own slot for this wall and is
/// zeroed when the contact is open. The geometry is in S, the contact force in F (the
/// precision mode's state and force scalars).
template <bool kFriction, class S = Real, class F = S>
HOPPER_HD HOPPER_FORCE_INLINE Contribution wall_contribution(const PairMaterial& mat, const WallContactT<S>& c,
                                                Scalar<S> radius, Scalar<S> mass, Vec3T<S> velocity,
                                                Vec3T<S> omega, Vec3* history, Real dt) {
    Contribution out;
    if (!c.touching) {
        if constexpr (kFriction) *history = Vec3{};
        return out;
    }
    const S dn = radius - c.distance;
    const S arm = radius - dn / 2;
    const Vec3T<S> arm_omega = kFriction ? arm * omega : Vec3T<S>{};
    const Vec3T<F> n = vec_cast<F>(c.normal);
    const ContactForce<F> cf = hertz_mindlin<kFriction, F>(
        mat, F(radius), F(mass), n, F(dn), vec_cast<F>(velocity), vec_cast<F>(arm_omega), history, F(dt));
    out.force = vec_cast<Real>(cf.normal * n + cf.tangential);
    if constexpr (kFriction) out.torque = vec_cast<Real>(contact_torque<F>(F(arm), n, cf.tangential));
    out.touching = true;
    return out;
}

/// What a touching pair's contact reads of its two bodies a and b, in scalar S (a double, or
/// SimdReal with one pair per lane); M says per body whether it is glued (bool, or a SimdMask).
template <class S, class M = bool>
struct PairBodies {
    Vec3T<S> d;  ///< x_a - x_b
    S dist2;     ///< |d|^2, below (R_a + R_b)^2
    S ra, rb, ma, mb;
    M fixed_a, fixed_b;
    Vec3T<S> vr;      ///< v_a - v_b
    Vec3T<S> wa, wb;  ///< spins (unread without friction)
};

/// The force on a of one touching pair and its torques on a and on b, in scalar F, the torques
/// kept as contact_torque's two factors: body k's is arm_k * (n x F_t), arm_k = -c_k. Computed
/// once, it serves both rows of the pair (the CPU's half-list loops); a row computing it for
/// itself keeps its own body's share (on).
template <class F>
struct PairForce {
    Vec3T<F> force_on_a;
    Vec3T<F> n_cross_ft;
    F arm_a = 0, arm_b = 0;

    HOPPER_HD Vec3T<F> torque_on_a() const { return arm_a * n_cross_ft; }
    HOPPER_HD Vec3T<F> torque_on_b() const { return arm_b * n_cross_ft; }
    /// Body a's share, or b's (the opposite force; x - y and x + (-y) round alike), in Real.
    HOPPER_HD Contribution on(bool a) const {
        return {vec_cast<Real>(a ? force_on_a : -force_on_a), vec_cast<Real>(a ? torque_on_a() : torque_on_b()), true};
    }
    /// The same values in scalar G (exact where G is as wide or wider).
    template <class G>
    HOPPER_HD PairForce<G> as() const {
        return {vec_cast<G>(force_on_a), vec_cast<G>(n_cross_ft), G(arm_a), G(arm_b)};
    }
};

/// Whether spheres whose centres are dist2 apart squared, radii summing to sum_r, are apart:
/// every pair's contact test (pair_force; the CPU's pair queue, cpu/pair_lanes.hpp).
template <class S>
HOPPER_HD inline bool spheres_apart(Scalar<S> dist2, Scalar<S> sum_r) {
    return dist2 >= sum_r * sum_r;
}

/// The contact of a touching pair (docs/model.md §1-§4) with its tangential history `hist`
/// (in H; null without friction): the geometry in S, the contact force in F.
template <bool kF, class S, class F, class M, class H>
HOPPER_HD HOPPER_FORCE_INLINE PairForce<F> touching_pair(const ForceParams& prm, const PairBodies<S, M>& p,
                                                         Vec3T<Scalar<H>>* hist) {
    const S dist = hd::sqrt(p.dist2);
    const Vec3T<S> nrm = (1 / dist) * p.d;
    const S sum_r = p.ra + p.rb;
    const S dn = sum_r - dist;
    const S ca = p.ra - dn / 2, cb = p.rb - dn / 2;
    const S r_star = p.ra * p.rb / sum_r;
    // a glued partner has infinite mass: m* is the moving body's own (as for a wall)
    const S m_star = select(p.fixed_b, p.ma, select(p.fixed_a, p.mb, p.ma * p.mb / (p.ma + p.mb)));
    const Vec3T<S> arm_omega = kF ? ca * p.wa + cb * p.wb : Vec3T<S>{};
    const Vec3T<F> n = vec_cast<F>(nrm);
    const ContactForce<F> cf = hertz_mindlin<kF, F, H>(prm.particle_particle, F(r_star), F(m_star), n, F(dn),
                                                       vec_cast<F>(p.vr), vec_cast<F>(arm_omega), hist,
                                                       F(prm.dt));
    PairForce<F> out;
    out.force_on_a = cf.normal * n + cf.tangential;
    if constexpr (kF) {
        // contact_torque's product, (-c) * (n x F_t), in two factors shared by a and b
        out.n_cross_ft = cross(n, cf.tangential);
        out.arm_a = -F(ca);
        out.arm_b = -F(cb);
    }
    return out;
}

/// The contact of the pair of particles a < b (by id, both active) with its tangential history
/// `hist` (null without friction) into `out`; false, and the history reset, where they are
/// apart. The overlap and the pair's geometry are in FS::StateReal, the contact force in
/// FS::ForceReal (docs/architecture.md "Precision modes").
template <class FS>
HOPPER_HD HOPPER_FORCE_INLINE bool pair_force(const ForceParams& prm, const ParticleView& p, int64_t a, int64_t b,
                                              Vec3* hist, PairForce<typename FS::ForceReal>& out) {
    constexpr bool kF = FS::kFriction;
    using S = typename FS::StateReal;
    using F = typename FS::ForceReal;
    PairBodies<S> bodies;
    bodies.ra = S(p.radius[a]);
    bodies.rb = S(p.radius[b]);
    bodies.d = vec_cast<S>(p.position[a]) - vec_cast<S>(p.position[b]);
    const S sum_r = bodies.ra + bodies.rb;
    bodies.dist2 = norm2(bodies.d);
    if (spheres_apart<S>(bodies.dist2, sum_r)) {
        if constexpr (kF) *hist = Vec3{};  // separated: history resets
        return false;
    }
    bodies.ma = S(p.mass[a]);
    bodies.mb = S(p.mass[b]);
    bodies.fixed_a = p.active[a] == kFixedParticle;
    bodies.fixed_b = p.active[b] == kFixedParticle;
    bodies.vr = vec_cast<S>(p.velocity[a]) - vec_cast<S>(p.velocity[b]);
    if constexpr (kF) {
        bodies.wa = vec_cast<S>(p.omega[a]);
        bodies.wb = vec_cast<S>(p.omega[b]);
    }
    out = touching_pair<kF, S, F, bool, Real>(prm, bodies, hist);
    return true;
}

/// Entry e of particle i's row, in canonical orientation (pair_force), so the two rows
/// that hold a pair compute bit-identical forces and histories (docs/architecture.md
/// "Deterministic"); the force and torque returned are those on i. The history of an open
/// contact (partner gone or separated) is reset.
template <class FS>
HOPPER_HD inline Contribution row_contribution(const ForceParams& prm, const ParticleView& p,
                                               int64_t i, const RowView& row, int32_t e) {
    const int64_t k = row.begin + e * row.stride;
    const int64_t j = row.partner[k];
    Vec3* hist = FS::kFriction ? &row.history[k] : nullptr;
    if (!p.active[j]) {
        if constexpr (FS::kFriction) *hist = Vec3{};
        return Contribution{};
    }
    const bool i_is_a = p.first_of_pair(i, j);
    PairForce<typename FS::ForceReal> f;
    if (!pair_force<FS>(prm, p, i_is_a ? i : j, i_is_a ? j : i, hist, f)) return Contribution{};
    return f.on(i_is_a);
}

/// The walls a particle may touch, in the order their forces are summed.
enum WallTerm : int { kTermCylinder, kTermBottom, kTermBaffle, kWallTerms };

/// Wall term s of particle i: the cylinder; the bottom surface (face, or off the face on the
/// orifice side the rim edge; on a flat bottom with the baffle closed the whole plane: one
/// surface, one history slot); the closed baffle's own contact on a cone (walls.hpp).
template <class FS>
HOPPER_HD HOPPER_FORCE_INLINE Contribution wall_term(const ForceParams& prm, const FunnelGeometry& g,
                                        bool baffle_closed, const ParticleView& p, int64_t i,
                                        const WallHistoryView& wall, int s) {
    constexpr bool kF = FS::kFriction;
    using S = typename FS::StateReal;
    using F = typename FS::ForceReal;
    const Vec3T<S> xi = vec_cast<S>(p.position[i]), vi = vec_cast<S>(p.velocity[i]);
    const Vec3T<S> wi = kF ? vec_cast<S>(p.omega[i]) : Vec3T<S>{};
    const S ri = S(p.radius[i]), mi = S(p.mass[i]);
    const PairMaterial& pw = prm.particle_wall;
    if (s == kTermCylinder) {  // velocity relative to the wall's (axially sliding) surface
        const Vec3T<S> v_rel = vi - Vec3T<S>{0, 0, S(g.cylinder_wall_speed)};  // exact when 0
        return wall_contribution<kF, S, F>(pw, cylinder_contact(g, xi, ri), ri, mi, v_rel, wi,
                                           wall.slot(kWallCylinder), prm.dt);
    }
    if (s == kTermBottom)
        return wall_contribution<kF, S, F>(pw, bottom_contact<FS::kCone>(g, xi, ri, baffle_closed), ri, mi,
                                           vi, wi, wall.slot(kWallBottom), prm.dt);
    // the flat bottom's baffle is in its floor plane; an open baffle's slot was cleared on opening
    if (!FS::kCone || !baffle_closed) return Contribution{};
    return wall_contribution<kF, S, F>(pw, baffle_disc_contact(g, xi, ri), ri, mi, vi, wi,
                                       wall.slot(kWallBaffle), prm.dt);
}

/// Opening the baffle: clears the history of particle i's baffle contact (baffle_history_slot),
/// the same on every backend; every other contact keeps its spring.
template <class FS>
HOPPER_HD inline void drop_baffle_history(const FunnelGeometry& g, const ParticleView& p, int64_t i,
                                          const WallHistoryView& wall) {
    if constexpr (FS::kFriction) {
        const int slot = baffle_history_slot<FS::kCone>(g, vec_cast<typename FS::StateReal>(p.position[i]));
        if (slot >= 0) *wall.slot(slot) = Vec3{};
    }
}

/// The largest overlap of active particle i with a listed partner or a wall, over its radius
/// (the watchdog's measure of a contact gone too deep; the same contacts particle_forces sums).
template <class FS>
HOPPER_HD inline Real max_overlap_ratio(const FunnelGeometry& g, bool baffle_closed,
                                        const ParticleView& p, int64_t i, const RowView& row) {
    using S = typename FS::StateReal;
    const Vec3T<S> xi = vec_cast<S>(p.position[i]);
    const S ri = S(p.radius[i]);
    S worst = 0;
    for (int32_t e = 0; e < row.count; ++e) {
        const int64_t j = row.partner[row.begin + e * row.stride];
        if (!p.active[j]) continue;
        const S rj = S(p.radius[j]);
        const S dn = ri + rj - hd::sqrt(norm2(vec_cast<S>(p.position[j]) - xi));
        if (dn > 0) worst = hd::fmax(worst, dn / hd::fmin(ri, rj));
    }
    const WallContactT<S> walls[kWallTerms] = {cylinder_contact(g, xi, ri),
                                               bottom_contact<FS::kCone>(g, xi, ri, baffle_closed),
                                               baffle_contact<FS::kCone>(g, xi, ri, baffle_closed)};
    for (const WallContactT<S>& c : walls)
        if (c.touching) worst = hd::fmax(worst, (ri - c.distance) / ri);
    return Real(worst);
}

/// The weight of particle i: where every particle's force sum starts.
template <class FS>
HOPPER_HD inline ForceTorque weight(const ForceParams& prm, const ParticleView& p, int64_t i) {
    using S = typename FS::StateReal;
    return {vec_cast<Real>(S(p.mass[i]) * vec_cast<S>(prm.gravity)), Vec3{}};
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
    using S = typename FS::StateReal;
    const int G = lanes.size(), lane = lanes.rank();
    ForceTorque out = weight<FS>(prm, p, i);
    for (int32_t e0 = 0; e0 < row.count; e0 += G) {
        const int32_t e = e0 + lane;
        const Contribution mine = e < row.count ? row_contribution<FS>(prm, p, i, row, e) : Contribution{};
        for (int k = 0; k < G && e0 + k < row.count; ++k) add<kF, S>(out, lanes.from(mine, k));
    }
    for (int s0 = 0; s0 < kWallTerms; s0 += G) {
        const int s = s0 + lane;
        const Contribution mine = s < kWallTerms ? wall_term<FS>(prm, g, baffle_closed, p, i, wall, s) : Contribution{};
        for (int k = 0; k < G && s0 + k < kWallTerms; ++k) add<kF, S>(out, lanes.from(mine, k));
    }
    return out;
}

}  // namespace hopper
