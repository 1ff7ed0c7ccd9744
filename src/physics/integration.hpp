#pragma once
#include "core/host_device.hpp"
#include "core/vec3.hpp"

namespace hopper {

/// Velocity Verlet (kick-drift-kick) as in LIGGGHTS fix nve/sphere (physics.md 7):
/// v <- v + (dt/2) F/m ; x <- x + dt v ; forces ; v <- v + (dt/2) F/m. The same half kick
/// advances the angular velocity with the torque and I = (2/5) m R^2 (isotropic spheres, no
/// gyroscopic term).
HOPPER_HD inline void half_kick(Vec3& velocity, Vec3 force, Real inv_mass, Real dt) {
    velocity += (Real(0.5) * dt * inv_mass) * force;
}

HOPPER_HD inline void drift(Vec3& position, Vec3 velocity, Real dt) { position += dt * velocity; }

/// Moment of inertia of a solid sphere, I = (2/5) m R^2.
HOPPER_HD inline Real sphere_inertia(Real mass, Real radius) {
    return Real(0.4) * mass * radius * radius;
}

}  // namespace hopper
