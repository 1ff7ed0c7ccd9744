#include <fmt/format.h>
#include <omp.h>

#include <chrono>

#include "app/commands.hpp"
#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "sim/backend.hpp"
#include "sim/pour.hpp"

namespace hopper {

namespace {

struct Timing {
    double us_per_step = 0;
    double particle_steps_per_s = 0;
    int64_t particles = 0;
};

Timing time_steps(Backend& backend, StepCounters& c, int64_t steps) {
    const int64_t n = backend.observe().active;
    const auto t0 = std::chrono::steady_clock::now();
    backend.advance(steps, c);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {1e6 * s / steps, n * steps / s, n};
}

}  // namespace

int bench_command(const BenchOptions& o) {
    const SceneDesc base = load_scene(o.scene);
    fmt::print("# hopper CPU benchmark: {} ({} particles, D = {:.2f} d, theta = {:g} deg, "
               "dt = {:.1e} s, double)\n",
               o.scene, base.count, base.orifice_diameter / base.diameter, base.cone_angle_deg,
               base.time_step);
    fmt::print("# pile: lattice fill, {} warm-up steps; discharge timed {} steps after opening\n",
               o.warmup_steps, o.discharge_lead_steps);
    fmt::print("| variant | threads | stage | particles | us/step | particle-steps/s |\n");
    fmt::print("|---|---|---|---|---|---|\n");
    for (const bool friction : {true, false}) {
        SceneDesc scene = base;
        scene.pour_mode = PourMode::Lattice;
        if (!friction) scene.particle.friction = scene.wall.friction = 0;
        const Features f = derive_features(scene);
        const SimParams params = make_sim_params(scene);
        for (const int threads : o.threads) {
            omp_set_num_threads(threads);
            auto backend = make_cpu_backend(f, params);
            SimState state;
            state.particles.rotation = f.friction;
            Pourer pourer(scene, 0);
            pourer.insert(state.particles, -1e300);
            backend->load(state);
            StepCounters c;
            backend->advance(o.warmup_steps, c);
            const Timing settle = time_steps(*backend, c, o.steps);
            backend->set_baffle(false);
            backend->advance(o.discharge_lead_steps, c);
            const Timing discharge = time_steps(*backend, c, o.steps);
            const char* name = friction ? "friction" : "frictionless";
            for (const auto& [stage, t] : {std::pair{"settling", settle}, std::pair{"discharge", discharge}})
                fmt::print("| {} | {} | {} | {} | {:.1f} | {:.3e} |\n", name, threads, stage,
                           t.particles, t.us_per_step, t.particle_steps_per_s);
            std::fflush(stdout);
        }
    }
    return 0;
}

}  // namespace hopper
