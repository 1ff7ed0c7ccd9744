#pragma once
#include <vector>

#include "core/vec3.hpp"
#include "scene/scene.hpp"

namespace hopper {

/// The glued spheres of a rough floor (`funnel.floor: rough`, docs/validation.md V-16): a
/// hexagonal monolayer of spheres of the particle diameter resting on the flat bottom (centres
/// at z = r, neighbours touching), inside the cylinder and clear of the orifice (no sphere
/// overhangs the opening). They take part in contacts as bodies of infinite mass and never
/// move. Empty for a smooth floor.
std::vector<Vec3> rough_floor_sites(const SceneDesc& scene);

/// Height of the floor's top above the bottom plane (0 for a smooth floor): inserted
/// particles start above it.
Real floor_top(const SceneDesc& scene);

}  // namespace hopper
