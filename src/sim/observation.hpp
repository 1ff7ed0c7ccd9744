#pragma once
#include <cstdint>

#include "core/host_device.hpp"
#include "core/vec3.hpp"
#include "physics/integration.hpp"
#include "physics/walls.hpp"

namespace hopper {

/// Quantities the stage machine decides on, reduced in an order-independent way.
struct Observation {
    int64_t active = 0;              ///< particles not yet removed
    int64_t in_funnel = 0;           ///< active and not yet counted out
    int64_t kinetic_energy = 0;      ///< total kinetic energy in units of SimParams::energy_unit
    int64_t potential_energy = 0;    ///< total m g z in units of kPotentialUnits energy units
    Real max_speed_near_orifice = 0; ///< largest speed within observe_radius of the orifice
    Real max_height = -1e300;        ///< highest centre
    Real max_speed = 0;              ///< largest speed anywhere
    int64_t nonfinite = 0;           ///< particles with a NaN or infinite position or velocity
    int64_t escaped = 0;             ///< particles outside the cylinder wall
    Real max_overlap = 0;            ///< deepest contact, overlap over the particle's radius
};

/// The potential energy's fixed-point unit, in energy units (coarser than the kinetic energy's:
/// heights reach metres, and the sum of a million particles must stay far from overflow).
constexpr Real kPotentialUnits = 1000;

/// Contacts deeper than this fraction of the radius stop a run (the watchdog): the study's
/// material overlaps by ~0.2 % of a radius at 1 m/s and ~1.4 % at 10 m/s; a softened or a
/// too-coarsely stepped scene that goes past 10 % no longer models rigid grains.
constexpr Real kMaxOverlapRatio = 0.1;

/// True for a finite value (x - x is NaN for infinities and NaN); works in host and device code.
HOPPER_HD inline bool is_finite(Real x) { return x - x == 0; }

/// One active particle's part of an Observation. Sums are integers (the kinetic energy in
/// fixed point) and the rest are maxima, so any reduction order gives the same bits.
struct ParticleObservation {
    bool nonfinite = false;
    bool escaped = false;
    int64_t kinetic_energy = 0;
    int64_t potential_energy = 0;
    Real speed = 0;
    Real speed_near_orifice = 0;
    Real height = -1e300;
};

/// `omega` is ignored without rotation (pass a zero vector); `gravity` is the acceleration
/// vector (the potential energy is -m gravity . x).
HOPPER_HD inline ParticleObservation observe_particle(const FunnelGeometry& g, Vec3 x, Vec3 v,
                                                      Vec3 omega, Real radius, Real mass,
                                                      Real energy_unit, Real observe_radius,
                                                      Vec3 gravity) {
    ParticleObservation o;
    const Real v2 = norm2(v);
    if (!is_finite(v2) || !is_finite(norm2(x))) {
        o.nonfinite = true;
        return o;
    }
    const Real ke = Real(0.5) * mass * v2 + Real(0.5) * sphere_inertia(mass, radius) * norm2(omega);
    const Real units = ke / energy_unit;
    o.kinetic_energy = llround(units < Real(1e15) ? units : Real(1e15));  // exact integer sum
    const Real pe = -mass * dot(gravity, x) / (energy_unit * kPotentialUnits);
    o.potential_energy = llround(fmax(fmin(pe, Real(1e15)), Real(-1e15)));
    o.escaped = outside_cylinder(g, x, radius);
    o.speed = sqrt(v2);
    if (norm2(x) < observe_radius * observe_radius) o.speed_near_orifice = o.speed;
    o.height = x.z;
    return o;
}

}  // namespace hopper
