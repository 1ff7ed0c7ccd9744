#pragma once
#include <cstdint>
#include <string>

#include "physics/material.hpp"
#include "scene/scene.hpp"

namespace hopper {

/// What the slots of one replica pool share: the GPU engine is built once from its base
/// scene's (features, particles, material pairs with their contact conventions, time step,
/// neighbour skin, cell-grid extent, check interval), and its watchdogs judge every slot by one
/// pour and energy scale. What a slot may vary is the rest: the funnel's orifice and cone angle
/// (within one feature set), the seed, the stage rules and the exit depth (cuda::SlotConfig).
/// Scenes share a pool exactly when their SharedParams are equal; the comparison is the
/// defaulted one, so a field added here (or to PairMaterial) is compared without a list to
/// keep. The study groups its configurations into pools by it; the GPU pool refuses a scene
/// whose SharedParams are not its base scene's.
struct SharedParams {
    std::string features;  ///< derive_features(s).describe()
    int64_t capacity = 0;
    Real diameter = 0, density = 0;
    PairMaterial particle_particle{}, particle_wall{};
    Real funnel_diameter = 0, gravity = 0, dt = 0, skin = 0, grid_bottom = 0, grid_top = 0;
    PourMode pour_mode = PourMode::Layers;
    Real pour_height = 0, pour_speed = 0, pour_speed_spread = 0;
    int64_t check_every = 0;
    Real settle_kinetic_energy = 0, energy_unit = 0, speed_limit = 0;

    bool operator==(const SharedParams&) const = default;
};

SharedParams shared_params(const SceneDesc& s);

}  // namespace hopper
