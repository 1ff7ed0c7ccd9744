#pragma once
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "backends/backend_factory.hpp"
#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "physics/particle_view.hpp"
#include "scene/scene.hpp"
#include "sim/backend.hpp"
#include "sim/pour.hpp"
#include "sim/replica_result.hpp"

namespace hopper::test {

/// The `particles:` section of the study material (docs/model.md §8, the study parameters) with restitution e.
inline std::string study_particles_yaml(double restitution) {
    return "particles:\n  diameter: 1.0e-3\n  density: 2500\n  young_modulus: 70.0e9\n"
           "  poisson_ratio: 0.25\n  friction: 0.2\n  restitution: " +
           std::to_string(restitution) + "\n";
}

/// A whole text file, and a text written to a file.
inline std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
inline void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// A scene from YAML text (parsed and validated like a file).
inline SceneDesc scene(const std::string& yaml) { return parse_scene(yaml, "<test>"); }

/// 250 softened spheres (E = 0.7 GPa) as a jittered lattice in an 8 d funnel with a 2.4 d
/// orifice: within a few thousand steps it falls onto the baffle and the walls and forms a
/// contact network; opened, it flows out. `funnel_extra` adds lines to the funnel section.
inline SceneDesc lattice_pile(const std::string& funnel_extra = "") {
    return scene(R"(particles:
  count: 250
  diameter: 1.0e-3
  density: 2500
  young_modulus: 0.7e9
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
funnel:
  diameter: 8 d
  orifice_diameter: 2.4 d
)" + funnel_extra + R"(time_step: 2.0e-6
pour:
  mode: lattice
  height: 16 d
  seed: 5
)");
}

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

/// Two result rows of the same replica agree in every simulated quantity (not the wall time).
/// A view over a few particles' arrays (omega and id may be null).
inline ParticleView view_of_arrays(const Vec3* x, const Vec3* v, const Vec3* omega, const Real* radius,
                                   const Real* mass, const uint8_t* active, const int64_t* id) {
    ParticleView view{};  // the fields not given (force, torque, exited, wall histories) stay null
    std::tie(view.position, view.velocity, view.omega, view.radius, view.mass, view.active, view.id) =
        std::make_tuple(x, v, omega, radius, mass, active, id);
    return view;
}

inline void expect_same_row(const ReplicaResult& a, const ReplicaResult& b) {
    EXPECT_EQ(a.replica, b.replica);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.avalanche_size, b.avalanche_size);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.clog_time, b.clog_time);
    EXPECT_EQ(a.pour_time, b.pour_time);
    EXPECT_EQ(a.settle_time, b.settle_time);
    EXPECT_EQ(a.particles_remaining, b.particles_remaining);
}

}  // namespace hopper::test
