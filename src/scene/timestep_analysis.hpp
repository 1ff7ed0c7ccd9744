#pragma once
#include <string>

#include "scene/scene.hpp"

namespace hopper {

/// The time-step analysis of a scene (docs/model.md §6): Rayleigh time, Hertz collision times at the
/// largest expected impact speed, steps per collision and the velocity-Verlet stability limit.
struct TimestepAnalysis {
    Real impact_speed = 0;      ///< largest expected impact speed [m/s]
    Real rayleigh_time = 0;     ///< t_R of the particle material [s]
    Real contact_time_pp = 0;   ///< Hertz t_c, particle-particle, at impact_speed [s]
    Real contact_time_pw = 0;   ///< Hertz t_c, particle-wall [s]
    Real max_overlap_pp = 0;    ///< elastic delta_max, particle-particle [m]
    Real max_overlap_pw = 0;    ///< elastic delta_max, particle-wall [m]
    Real stability_limit = 0;   ///< largest stable dt [s]
    Real steps_per_collision = 0;  ///< min(t_c)/dt
    Real time_step = 0;            ///< the scene's dt [s]

    bool unstable() const;  ///< dt above the stability limit or collisions unresolved: refuse
    bool coarse() const;    ///< stable but fewer than kCoarseSteps steps per collision: warn
    static constexpr Real kMinStepsPerCollision = 3;
    static constexpr Real kCoarseSteps = 10;
};

/// Largest expected impact speed: the initial speed plus free fall from the highest start
/// point to the orifice plane.
Real expected_impact_speed(const SceneDesc& scene);

TimestepAnalysis analyse_timestep(const SceneDesc& scene);

/// `neighbor_skin: auto`: the skin that lets a grain at the expected impact speed take
/// kAutoSkinSteps steps before it has moved skin/2 and forces a rebuild, within [0.1 d, 0.5 d].
/// A stiff scene's step is short and 0.1 d suffices; a softened one's is long, and a thin skin
/// rebuilds every few steps (hopper run's profile shows it). The skin never changes a result.
Real auto_neighbor_skin(const SceneDesc& scene);
constexpr Real kAutoSkinSteps = 20;

/// A one-paragraph human-readable report of the analysis.
std::string describe_timestep(const SceneDesc& scene, const TimestepAnalysis& a);

}  // namespace hopper
