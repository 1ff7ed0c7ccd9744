#include "scene/funnel_shape.hpp"

#include <algorithm>
#include <cmath>

namespace hopper {

FunnelShape funnel_shape(const SceneDesc& s) {
    FunnelShape f;
    f.orifice_radius = s.orifice_diameter / 2;
    f.cylinder_radius = s.funnel_diameter / 2;
    f.tan_theta = std::tan(s.cone_angle_deg * M_PI / 180);
    f.cone_top_z = (f.cylinder_radius - f.orifice_radius) * f.tan_theta;
    return f;
}

FunnelGeometry funnel_geometry(const SceneDesc& s) {
    const FunnelShape f = funnel_shape(s);
    const Real theta = s.cone_angle_deg * M_PI / 180;
    FunnelGeometry g;
    g.orifice_radius = f.orifice_radius;
    g.cylinder_radius = f.cylinder_radius;
    g.cone_sin = std::sin(theta);
    g.cone_cos = std::cos(theta);
    g.cone_length = (f.cylinder_radius - f.orifice_radius) / g.cone_cos;
    g.cone_top_z = f.cone_top_z;
    g.cylinder_wall_speed = s.cylinder_wall_speed;
    return g;
}

Real FunnelShape::radius_at(Real z) const {
    if (tan_theta == 0 || z >= cone_top_z) return cylinder_radius;
    return orifice_radius + z / tan_theta;
}

Real FunnelShape::volume_below(Real height) const {
    const Real h_cone = std::min(height, cone_top_z);
    const Real r_top = radius_at(h_cone);
    const Real frustum = M_PI * h_cone / 3 *
                         (orifice_radius * orifice_radius + orifice_radius * r_top + r_top * r_top);
    const Real cylinder = height > cone_top_z
                              ? M_PI * cylinder_radius * cylinder_radius * (height - cone_top_z)
                              : 0;
    return frustum + cylinder;
}

bool FunnelShape::contains(Vec3 p, Real radius) const {
    const Real rho = std::sqrt(p.x * p.x + p.y * p.y);
    if (rho + radius <= orifice_radius) return true;  // in the orifice column
    if (rho + radius > cylinder_radius) return false;
    const Real theta = std::atan(tan_theta);
    const Real dr = rho - orifice_radius;
    const Real s = dr * std::cos(theta) + p.z * std::sin(theta);
    if (s < 0) return std::hypot(dr, p.z) >= radius && p.z > -radius;  // beside the rim
    return p.z * std::cos(theta) - dr * std::sin(theta) >= radius;    // above the bottom face
}

double FunnelShape::capacity(Real height, Real radius, PourMode mode) const {
    const Real v_particle = 4.0 / 3.0 * M_PI * radius * radius * radius;
    if (mode == PourMode::Lattice) {
        const Real cell = kLatticeSpacing * 2 * radius;
        return 0.85 * volume_below(height) / (cell * cell * cell);  // boundary cells are lost
    }
    // a poured pile packs at ~0.6; keep room for the last layers in flight
    return 0.55 * volume_below(height - 2 * radius) / v_particle;
}

}  // namespace hopper
