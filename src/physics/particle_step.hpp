#pragma once
#include <cstdint>

#include "core/host_device.hpp"
#include "core/vec3.hpp"
#include "physics/integration.hpp"

namespace hopper {

/// What one particle's first half step did at the outlet.
struct Passage {
    bool exited_now = false;  ///< its centre fell below the exit plane this step
    bool removed = false;     ///< it is below the removal plane: out of the simulation
};

/// What the first half of a step reports over a backend's particles.
struct FirstHalfStep {
    int64_t exits = 0;   ///< particles counted out of the orifice this step
    Real max_disp2 = 0;  ///< largest squared displacement since the last rebuild
};

/// One moving particle as velocity Verlet's kicks and drift see it: its position, velocity and
/// spin, changed in place (the spin null without friction), and the force, torque, mass and
/// radius they read. Each backend makes it from its own fields.
struct VerletParticle {
    Vec3& x;
    Vec3& v;
    Vec3* w;
    Vec3 f, t;
    Real m, r;
};

/// Particle i of a backend's fields (a CPU store, the GPU's view: the names of the field list)
/// as the kicks and drift see it: its position, velocity and spin at x, v and w (the fields
/// themselves, or copies in registers; w null without friction), its force, torque, mass and
/// radius read from the fields.
template <class FS, class Fields>
HOPPER_HD HOPPER_FORCE_INLINE VerletParticle verlet_particle(const Fields& p, int64_t i, Vec3& x, Vec3& v, Vec3* w) {
    return {x, v, w, p.force[i], FS::kFriction ? p.torque[i] : Vec3{}, p.mass[i], p.radius[i]};
}

/// The outlet's planes (docs/model.md §7): a particle is counted out below exit_z, removed
/// below removal_z.
struct OutletPlanes {
    Real exit_z, removal_z;
};

/// Velocity Verlet's half kick (docs/model.md §6) of v and, with friction, of the spin.
template <class FS>
HOPPER_HD HOPPER_FORCE_INLINE void second_half(const VerletParticle& p, Real dt) {
    using S = typename FS::StateReal;
    half_kick<S>(p.v, p.f, 1 / p.m, dt);
    if constexpr (FS::kFriction) half_kick<S>(*p.w, p.t, 1 / sphere_inertia(p.m, p.r), dt);
}

/// Velocity Verlet's first half for one moving particle (docs/model.md §6): the half kick
/// (second_half's, with the last step's force) and the drift; then the outlet's rules
/// (docs/model.md §7): counted out once, when its centre passes below exit_z (`exited` set),
/// and removed below removal_z. Both backends step every particle with this function.
template <class FS>
HOPPER_HD HOPPER_FORCE_INLINE Passage first_half(const VerletParticle& p, Real dt, OutletPlanes outlet,
                                                 uint8_t& exited) {
    second_half<FS>(p, dt);
    drift<typename FS::StateReal>(p.x, p.v, dt);
    Passage out;
    if (!exited && p.x.z < outlet.exit_z) {
        exited = 1;
        out.exited_now = true;
    }
    out.removed = p.x.z < outlet.removal_z;
    return out;
}

/// The neighbour rows are rebuilt once some particle has moved more than half the skin since
/// the last rebuild (then no pair can have come within the contact range unlisted).
HOPPER_HD inline bool needs_rebuild(Real max_disp2, Real skin) {
    const Real half_skin = skin / 2;
    return max_disp2 > half_skin * half_skin;
}

}  // namespace hopper
