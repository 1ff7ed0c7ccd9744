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

/// Velocity Verlet's first half for one moving particle (docs/model.md §6): the half kick of
/// v and, with friction, of the spin `w` (nullptr without), and the drift; then the outlet's
/// rules (docs/model.md §7): counted out once, when its centre passes below exit_z (`exited`
/// set), and removed below removal_z. Both backends step every particle with this function.
template <class FS>
HOPPER_HD HOPPER_FORCE_INLINE Passage first_half(Vec3& x, Vec3& v, Vec3* w, Vec3 f, Vec3 t,
                                                 Real m, Real r, Real dt, uint8_t& exited,
                                                 Real exit_z, Real removal_z) {
    using S = typename FS::StateReal;
    half_kick<S>(v, f, 1 / m, dt);
    if constexpr (FS::kFriction) half_kick<S>(*w, t, 1 / sphere_inertia(m, r), dt);
    drift<S>(x, v, dt);
    Passage out;
    if (!exited && x.z < exit_z) {
        exited = 1;
        out.exited_now = true;
    }
    out.removed = x.z < removal_z;
    return out;
}

/// Velocity Verlet's second half kick, with the new force and torque.
template <class FS>
HOPPER_HD HOPPER_FORCE_INLINE void second_half(Vec3& v, Vec3* w, Vec3 f, Vec3 t, Real m, Real r, Real dt) {
    using S = typename FS::StateReal;
    half_kick<S>(v, f, 1 / m, dt);
    if constexpr (FS::kFriction) half_kick<S>(*w, t, 1 / sphere_inertia(m, r), dt);
}

/// The neighbour rows are rebuilt once some particle has moved more than half the skin since
/// the last rebuild (then no pair can have come within the contact range unlisted).
HOPPER_HD inline bool needs_rebuild(Real max_disp2, Real skin) {
    const Real half_skin = skin / 2;
    return max_disp2 > half_skin * half_skin;
}

}  // namespace hopper
