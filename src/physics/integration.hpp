#pragma once
#include "core/host_device.hpp"
#include "core/vec3.hpp"

namespace hopper {

/// Velocity Verlet (kick-drift-kick) as in LIGGGHTS fix nve/sphere (docs/model.md §6):
/// v <- v + (dt/2) F/m ; x <- x + dt v ; forces ; v <- v + (dt/2) F/m. The same half kick
/// advances the angular velocity with the torque and I = (2/5) m R^2 (isotropic spheres, no
/// gyroscopic term). The update is computed in T, the precision mode's state scalar (the
/// stored values are double and hold T values).
template <class T = Real>
HOPPER_HD inline void half_kick(Vec3& velocity, Vec3 force, Real inv_mass, Real dt) {
    const T factor = T(0.5) * T(dt) * T(inv_mass);
    velocity = vec_cast<Real>(vec_cast<T>(velocity) + factor * vec_cast<T>(force));
}

template <class T = Real>
HOPPER_HD inline void drift(Vec3& position, Vec3 velocity, Real dt) {
    position = vec_cast<Real>(vec_cast<T>(position) + T(dt) * vec_cast<T>(velocity));
}

/// Moment of inertia of a solid sphere, I = (2/5) m R^2.
HOPPER_HD inline Real sphere_inertia(Real mass, Real radius) {
    return Real(0.4) * mass * radius * radius;
}

}  // namespace hopper
