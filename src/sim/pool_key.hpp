#pragma once
#include <string>

#include "scene/scene.hpp"

namespace hopper {

/// Scenes that one replica pool may hold together have equal keys: the same features,
/// particles, materials, time step, neighbour skin, cell-grid extent and check interval (what
/// the GPU engine shares across its slots) and the same pour and energy scale (what its
/// watchdogs judge every slot by). The funnel's orifice and cone angle, the seed, the stage
/// rules and the exit depth are per slot. The study groups its configurations into pools by
/// this key; the GPU pool refuses a scene whose key is not its base scene's.
std::string pool_key(const SceneDesc& s);

}  // namespace hopper
