#pragma once
#include <cmath>

#include "core/host_device.hpp"
#include "core/vec3.hpp"

namespace hopper {

/// Analytic funnel in its own frame: axis = z, orifice plane z = 0, orifice centre at the
/// origin. The cone (angle theta from the horizontal; theta = 0 is the flat bottom) runs from
/// the orifice rim (radius r_o, z = 0) up to the cylinder (radius r_c) at z = cone_top_z
/// = (r_c - r_o) tan(theta). The cylinder spans z >= cone_top_z. The baffle is the plane
/// z = baffle_z closing the orifice while it is in place.
struct FunnelGeometry {
    Real orifice_radius = 0;   ///< r_o = D/2 [m]
    Real cylinder_radius = 0;  ///< r_c = D0/2 [m]
    Real cone_sin = 0;         ///< sin(theta)
    Real cone_cos = 1;         ///< cos(theta)
    Real cone_length = 0;      ///< length of the cone's generatrix, (r_c - r_o)/cos(theta) [m]
    Real cone_top_z = 0;       ///< height of the cone-cylinder junction [m]
    Real baffle_z = 0;         ///< height of the baffle plane [m]
};

/// Tangential-history slots of a particle's wall contacts. The bottom face (flat or cone) and
/// the orifice rim are one continuous surface and never touch a particle at the same time, so
/// they share a slot: the spring carries over as a particle rolls from the face onto the edge.
enum WallSlot : int { kWallCylinder = 0, kWallBottom = 1, kWallBaffle = 2 };
constexpr int kWallSlots = 3;

/// A particle-wall contact: distance from the closest wall point to the centre and the unit
/// normal pointing from that wall point to the centre. Walls are spheres of infinite radius
/// and mass (physics.md 5), so the overlap is R - distance.
struct WallContact {
    bool touching = false;
    Real distance = 0;
    Vec3 normal{};
};

/// Is the centre farther from the axis than the cylinder wall plus a radius (the particle has
/// left the funnel through its wall)?
HOPPER_HD inline bool outside_cylinder(const FunnelGeometry& g, Vec3 p, Real radius) {
    const Real wall = g.cylinder_radius + radius;
    return p.x * p.x + p.y * p.y > wall * wall;
}

/// Unit radial vector of (x, y); the x axis on the funnel axis itself.
HOPPER_HD inline Vec3 radial_unit(Vec3 p, Real rho) {
    return rho > 0 ? Vec3{p.x / rho, p.y / rho, 0} : Vec3{1, 0, 0};
}

/// Inner side of the cylinder wall, for centres at or above the cone junction (below it the
/// cone face covers the concave corner).
HOPPER_HD inline WallContact cylinder_contact(const FunnelGeometry& g, Vec3 p, Real radius) {
    WallContact c;
    if (p.z < g.cone_top_z) return c;
    const Real rho = sqrt(p.x * p.x + p.y * p.y);
    c.distance = g.cylinder_radius - rho;
    if (c.distance >= radius || rho == 0) return c;
    c.touching = c.distance > 0;
    c.normal = -radial_unit(p, rho);
    return c;
}

/// Flat bottom (theta = 0): the plane z = 0 outside the orifice, r >= r_o.
HOPPER_HD inline WallContact flat_bottom_contact(const FunnelGeometry& g, Vec3 p, Real radius) {
    WallContact c;
    if (p.z <= 0 || p.z >= radius) return c;
    if (p.x * p.x + p.y * p.y < g.orifice_radius * g.orifice_radius) return c;
    c.touching = true;
    c.distance = p.z;
    c.normal = {0, 0, 1};
    return c;
}

/// Cone face of angle theta: in the (rho, z) half-plane the generatrix runs from (r_o, 0)
/// along t = (cos, sin); s = position of the centre's foot along it, distance along the inward
/// normal (-sin, cos). Only centres whose foot lies on the face (0 <= s <= length) touch it;
/// others touch the rim edge (s < 0) or the cylinder (s > length).
HOPPER_HD inline WallContact cone_contact(const FunnelGeometry& g, Vec3 p, Real radius) {
    WallContact c;
    const Real rho = sqrt(p.x * p.x + p.y * p.y);
    const Real dr = rho - g.orifice_radius;
    const Real dist = p.z * g.cone_cos - dr * g.cone_sin;
    if (dist <= 0 || dist >= radius) return c;
    const Real s = dr * g.cone_cos + p.z * g.cone_sin;
    if (s < 0 || s > g.cone_length) return c;
    const Vec3 er = radial_unit(p, rho);
    c.touching = true;
    c.distance = dist;
    c.normal = {-g.cone_sin * er.x, -g.cone_sin * er.y, g.cone_cos};
    return c;
}

/// The orifice rim: the circle of radius r_o in the plane z = 0. It acts on centres whose foot
/// is off the bottom face on the orifice side (s < 0), so face and edge distances join
/// continuously at s = 0 (physics.md 5, "orifice rim").
HOPPER_HD inline WallContact rim_contact(const FunnelGeometry& g, Vec3 p, Real radius) {
    WallContact c;
    const Real rho = sqrt(p.x * p.x + p.y * p.y);
    const Real dr = rho - g.orifice_radius;
    const Real s = dr * g.cone_cos + p.z * g.cone_sin;
    if (s >= 0) return c;
    const Real dist2 = dr * dr + p.z * p.z;
    if (dist2 >= radius * radius || dist2 == 0) return c;
    const Real dist = sqrt(dist2);
    const Vec3 er = radial_unit(p, rho);
    c.touching = true;
    c.distance = dist;
    c.normal = {dr / dist * er.x, dr / dist * er.y, p.z / dist};
    return c;
}

/// The baffle: the plane z = baffle_z, normal +z, acting on centres above it.
HOPPER_HD inline WallContact baffle_contact(const FunnelGeometry& g, Vec3 p, Real radius) {
    WallContact c;
    const Real dist = p.z - g.baffle_z;
    if (dist <= 0 || dist >= radius) return c;
    c.touching = true;
    c.distance = dist;
    c.normal = {0, 0, 1};
    return c;
}

}  // namespace hopper
