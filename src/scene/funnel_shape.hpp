#pragma once
#include "physics/walls.hpp"
#include "scene/scene.hpp"

namespace hopper {

/// Geometric facts about a scene's funnel used on the host: inside tests, volumes, capacity.
struct FunnelShape {
    Real orifice_radius = 0, cylinder_radius = 0, cone_top_z = 0, tan_theta = 0;

    /// Inner radius of the funnel at height z >= 0.
    Real radius_at(Real z) const;
    /// Volume of the funnel between z = 0 and z = height [m^3].
    Real volume_below(Real height) const;
    /// Is a sphere of this radius at p entirely inside (no wall overlap)? Centres below the
    /// orifice plane are inside only within the orifice.
    bool contains(Vec3 p, Real radius) const;
    /// About how many particles fit below `height` for the given pour mode.
    double capacity(Real height, Real radius, PourMode mode) const;
};

FunnelShape funnel_shape(const SceneDesc& scene);

/// The wall description used by the physics (physics/walls.hpp).
FunnelGeometry funnel_geometry(const SceneDesc& scene);

/// Spacing of the Lattice pour mode, in particle diameters.
constexpr Real kLatticeSpacing = 1.1;

}  // namespace hopper
