#pragma once
#include "core/vec3.hpp"
#include "physics/material.hpp"
#include "physics/particle_forces.hpp"
#include "physics/walls.hpp"
#include "scene/scene.hpp"

namespace hopper {

/// Everything a backend needs to advance the particles: derived once from the scene.
struct SimParams {
    Real dt = 0;
    Vec3 gravity{};
    FunnelGeometry funnel{};
    PairMaterial particle_particle{};  ///< material pair table: particle-particle
    PairMaterial particle_wall{};      ///< and particle-wall
    Real skin = 0;
    Real max_radius = 0;
    Real exit_z = 0;     ///< a particle is out when its centre falls below this
    Real removal_z = 0;  ///< and removed below this
    Real observe_radius = 0;  ///< "near the orifice": within this distance of its centre
    Real energy_unit = 0;     ///< fixed-point unit of kinetic-energy sums [J]
    Real speed_limit = 0;     ///< a faster particle means the run went unstable [m/s]
    int64_t capacity = 0;     ///< particles of one replica (ids run from 0 to capacity - 1)
    Real grid_bottom = 0;     ///< the GPU cell grid spans z from here ... [m]
    Real grid_top = 0;        ///< ... to here (centres outside are clamped into it)
};

SimParams make_sim_params(const SceneDesc& scene);

/// The part of SimParams every particle's force sum needs.
inline ForceParams force_params(const SimParams& p) {
    return {p.particle_particle, p.particle_wall, p.gravity, p.dt};
}

}  // namespace hopper
