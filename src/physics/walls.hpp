#pragma once
#include <cmath>

#include "core/host_device.hpp"
#include "core/vec3.hpp"
#include "state/particle_fields.hpp"

namespace hopper {

/// Analytic funnel in its own frame: axis = z, orifice plane z = 0, orifice centre at the
/// origin. The cone (angle theta from the horizontal; theta = 0 is the flat bottom) runs from
/// the orifice rim (radius r_o, z = 0) up to the cylinder (radius r_c) at z = cone_top_z
/// = (r_c - r_o) tan(theta). The cylinder spans z >= cone_top_z. The baffle closes the orifice
/// while it is in place: it covers the disc r < r_o of the orifice plane and nothing else
/// (docs/model.md §5.1). The cylinder's surface may slide
/// upward along the axis at cylinder_wall_speed (0 for the study): seen from the wall this is a
/// base lowered at that speed, which mobilises the wall friction of a resting pile (validation
/// V-18, Janssen); the wall's shape does not change.
struct FunnelGeometry {
    Real orifice_radius = 0;   ///< r_o = D/2 [m]
    Real cylinder_radius = 0;  ///< r_c = D0/2 [m]
    Real cone_sin = 0;         ///< sin(theta)
    Real cone_cos = 1;         ///< cos(theta)
    Real cone_length = 0;      ///< length of the cone's generatrix, (r_c - r_o)/cos(theta) [m]
    Real cone_top_z = 0;       ///< height of the cone-cylinder junction [m]
    Real cylinder_wall_speed = 0;  ///< upward speed of the cylinder's surface [m/s]
};

/// Tangential-history slots of a particle's wall contacts. The bottom face (flat or cone) and
/// the orifice rim are one continuous surface and never touch a particle at the same time, so
/// they share a slot: the spring carries over as a particle rolls from the face onto the edge.
/// On a flat bottom the closed baffle is part of that surface too (one plane); only on a cone,
/// where it meets the face at a corner, has it a slot of its own.
enum WallSlot : int { kWallCylinder = 0, kWallBottom = 1, kWallBaffle = 2 };
static_assert(kWallBaffle + 1 == kWallSlots, "a particle's wall-history slots (state/particle_fields.hpp)");

/// A particle-wall contact: distance from the closest wall point to the centre and the unit
/// normal pointing from that wall point to the centre. Walls are spheres of infinite radius
/// and mass (docs/model.md §5), so the overlap is R - distance. The wall functions compute in the
/// scalar of the position they get (the geometry is kept in double and rounded to it).
template <class T = Real>
struct WallContactT {
    bool touching = false;
    T distance = 0;
    Vec3T<T> normal{};
};
using WallContact = WallContactT<Real>;

/// Is the centre farther from the axis than the cylinder wall plus a radius (the particle has
/// left the funnel through its wall)?
template <class T = Real>
HOPPER_HD inline bool outside_cylinder(const FunnelGeometry& g, Vec3T<T> p, Scalar<T> radius) {
    const T wall = static_cast<T>(g.cylinder_radius) + radius;
    return p.x * p.x + p.y * p.y > wall * wall;
}

/// Unit radial vector of (x, y); the x axis on the funnel axis itself.
template <class T = Real>
HOPPER_HD inline Vec3T<T> radial_unit(Vec3T<T> p, Scalar<T> rho) {
    return rho > 0 ? Vec3T<T>{p.x / rho, p.y / rho, 0} : Vec3T<T>{1, 0, 0};
}

/// Inner side of the cylinder wall, for centres at or above the cone junction (below it the
/// cone face covers the concave corner).
template <class T = Real>
HOPPER_HD HOPPER_FORCE_INLINE WallContactT<T> cylinder_contact(const FunnelGeometry& g, Vec3T<T> p, Scalar<T> radius) {
    WallContactT<T> c;
    if (p.z < static_cast<T>(g.cone_top_z)) return c;
    // clearly inside (by more than rounding): no contact, and no square root for most particles
    const T inner = static_cast<T>(g.cylinder_radius) - radius;
    const T rho2 = p.x * p.x + p.y * p.y;
    if (inner > 0 && rho2 < inner * inner * T(0.999999)) return c;
    const T rho = hd::sqrt(rho2);
    c.distance = static_cast<T>(g.cylinder_radius) - rho;
    if (c.distance >= radius || rho == 0) return c;
    c.touching = c.distance > 0;
    c.normal = -radial_unit(p, rho);
    return c;
}

/// Is the centre's foot in the orifice plane inside the orifice (r < r_o)?
template <class T = Real>
HOPPER_HD inline bool over_orifice(const FunnelGeometry& g, Vec3T<T> p) {
    const T r_o = static_cast<T>(g.orifice_radius);
    return p.x * p.x + p.y * p.y < r_o * r_o;
}

/// Flat bottom (theta = 0): the plane z = 0 outside the orifice, r >= r_o; with the orifice
/// covered by the closed baffle, the whole plane: floor and baffle are then one flat surface,
/// one contact whichever side of the rim circle the centre is on (docs/model.md §5.1).
template <class T = Real>
HOPPER_HD inline WallContactT<T> flat_bottom_contact(const FunnelGeometry& g, Vec3T<T> p, Scalar<T> radius,
                                                     bool orifice_covered = false) {
    WallContactT<T> c;
    if (p.z <= 0 || p.z >= radius) return c;
    if (!orifice_covered && over_orifice(g, p)) return c;
    c.touching = true;
    c.distance = p.z;
    c.normal = {0, 0, 1};
    return c;
}

/// Cone face of angle theta: in the (rho, z) half-plane the generatrix runs from (r_o, 0)
/// along t = (cos, sin); s = position of the centre's foot along it, distance along the inward
/// normal (-sin, cos). Only centres whose foot lies on the face (0 <= s <= length) touch it;
/// others touch the rim edge (s < 0) or the cylinder (s > length).
template <class T = Real>
HOPPER_HD inline WallContactT<T> cone_contact(const FunnelGeometry& g, Vec3T<T> p, Scalar<T> radius) {
    WallContactT<T> c;
    const T sin_t = static_cast<T>(g.cone_sin), cos_t = static_cast<T>(g.cone_cos);
    const T rho = hd::sqrt(p.x * p.x + p.y * p.y);
    const T dr = rho - static_cast<T>(g.orifice_radius);
    const T dist = p.z * cos_t - dr * sin_t;
    if (dist <= 0 || dist >= radius) return c;
    const T s = dr * cos_t + p.z * sin_t;
    if (s < 0 || s > static_cast<T>(g.cone_length)) return c;
    const Vec3T<T> er = radial_unit(p, rho);
    c.touching = true;
    c.distance = dist;
    c.normal = {-sin_t * er.x, -sin_t * er.y, cos_t};
    return c;
}

/// The orifice rim: the circle of radius r_o in the plane z = 0. It acts on centres whose foot
/// is off the bottom face on the orifice side (s < 0), so face and edge distances join
/// continuously at s = 0 (docs/model.md §5).
template <class T = Real>
HOPPER_HD inline WallContactT<T> rim_contact(const FunnelGeometry& g, Vec3T<T> p, Scalar<T> radius) {
    WallContactT<T> c;
    const T rho = hd::sqrt(p.x * p.x + p.y * p.y);
    const T dr = rho - static_cast<T>(g.orifice_radius);
    const T s = dr * static_cast<T>(g.cone_cos) + p.z * static_cast<T>(g.cone_sin);
    if (s >= 0) return c;
    const T dist2 = dr * dr + p.z * p.z;
    if (dist2 >= radius * radius || dist2 == 0) return c;
    const T dist = hd::sqrt(dist2);
    const Vec3T<T> er = radial_unit(p, rho);
    c.touching = true;
    c.distance = dist;
    c.normal = {dr / dist * er.x, dr / dist * er.y, p.z / dist};
    return c;
}

/// The baffle on a cone bottom: the disc r < r_o of the orifice plane z = 0, acting on centres
/// above it whose foot lies on the disc. Cone face and disc meet at the rim circle in a concave
/// corner, where a particle touches both, each with the face's own law; the rim edge is covered.
template <class T = Real>
HOPPER_HD inline WallContactT<T> baffle_disc_contact(const FunnelGeometry& g, Vec3T<T> p, Scalar<T> radius) {
    WallContactT<T> c;
    if (p.z <= 0 || p.z >= radius || !over_orifice(g, p)) return c;
    c.touching = true;
    c.distance = p.z;
    c.normal = {0, 0, 1};
    return c;
}

/// The bottom surface's contact, the one of history slot kWallBottom: the cone face or the flat
/// floor and, off the face on the orifice side, the rim edge. While the baffle is closed the
/// rim is covered, and on a flat bottom the floor plane runs on over the baffle.
template <bool kCone, class T = Real>
HOPPER_HD HOPPER_FORCE_INLINE WallContactT<T> bottom_contact(const FunnelGeometry& g, Vec3T<T> p, Scalar<T> radius,
                                                bool baffle_closed) {
    // one variable, not a choice of two returned structs: its fields stay in registers
    WallContactT<T> c = kCone ? cone_contact(g, p, radius) : flat_bottom_contact(g, p, radius, baffle_closed);
    if (!c.touching && !baffle_closed) c = rim_contact(g, p, radius);
    return c;
}

/// The closed baffle's own contact (history slot kWallBaffle): on a cone bottom the disc; on a
/// flat bottom none, the baffle being part of the floor plane of bottom_contact.
template <bool kCone, class T = Real>
HOPPER_HD inline WallContactT<T> baffle_contact(const FunnelGeometry& g, Vec3T<T> p, Scalar<T> radius,
                                                bool baffle_closed) {
    if (!kCone || !baffle_closed) return WallContactT<T>{};
    return baffle_disc_contact(g, p, radius);
}

/// The wall-history slot that opening the baffle clears for a particle centred at p, or -1:
/// the baffle's contacts go, every other contact keeps its spring. On a cone that is the
/// baffle's own slot; on a flat bottom the floor slot of a particle whose centre is over the
/// orifice (its plane contact was with the baffle), and nothing for the others.
template <bool kCone, class T = Real>
HOPPER_HD inline int baffle_history_slot(const FunnelGeometry& g, Vec3T<T> p) {
    if (kCone) return kWallBaffle;
    return over_orifice(g, p) ? kWallBottom : -1;
}

}  // namespace hopper
