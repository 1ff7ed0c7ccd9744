#pragma once
#include <string>
#include <vector>

#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "scene/scene.hpp"
#include "sim/backend.hpp"
#include "sim/backend_factory.hpp"
#include "sim/pour.hpp"

namespace hopper::test {

/// The `particles:` section of the study material (study.md Table 1) with restitution e.
inline std::string study_particles_yaml(double restitution) {
    return "particles:\n  diameter: 1.0e-3\n  density: 2500\n  young_modulus: 70.0e9\n"
           "  poisson_ratio: 0.25\n  friction: 0.2\n  restitution: " +
           std::to_string(restitution) + "\n";
}

/// A scene from YAML text (parsed and validated like a file).
inline SceneDesc scene(const std::string& yaml) { return parse_scene(yaml, "<test>"); }

/// A backend loaded with the scene's initial particles (Given or Lattice mode).
struct Engine {
    SceneDesc scene;
    SimParams params;
    std::unique_ptr<Backend> backend;
    StepCounters counters;

    explicit Engine(const SceneDesc& s, bool baffle_closed = true,
                    BackendKind kind = BackendKind::Cpu)
        : scene(s), params(make_sim_params(s)),
          backend(make_backend(kind, derive_features(s), params)) {
        SimState state;
        state.particles.rotation = derive_features(s).friction;
        Pourer pourer(scene, 0);
        pourer.insert(state.particles, -1e300);
        backend->load(state);
        backend->set_baffle(baffle_closed);
    }
    void advance(int64_t steps) { backend->advance(steps, counters); }
    SimState state() const {
        SimState s;
        backend->store(s);
        return s;
    }
};

}  // namespace hopper::test
