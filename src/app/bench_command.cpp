#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <filesystem>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "sim/backend.hpp"
#include "sim/replica_run.hpp"

namespace hopper {

namespace {

struct Timing {
    double us_per_step = 0;
    double particle_steps_per_s = 0;
    int64_t particles = 0;
    double rebuilds_per_1000 = 0;  ///< neighbour rebuilds per 1000 steps
};

Timing time_steps(Backend& backend, StepCounters& c, int64_t steps) {
    const int64_t n = backend.observe().active, rebuilds = c.rebuilds;
    const auto t0 = std::chrono::steady_clock::now();
    backend.advance(steps, c);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {1e6 * s / steps, n * steps / s, n, 1000.0 * (c.rebuilds - rebuilds) / steps};
}

/// The settled pile of the scene (its own pour and settle stages), cached in `path`.
SimState settled_pile(const SceneDesc& scene, const std::string& path) {
    if (std::filesystem::exists(path)) {
        try {
            return read_checkpoint(path, scene).state;
        } catch (const RunError&) {
            fmt::print("# {} is not a pile of this scene; pouring a new one\n", path);
        }
    }
    SceneDesc pour = scene;
    pour.run_discharge = false;
    fmt::print("# pouring and settling the pile once (cached in {}) ...\n", path);
    std::fflush(stdout);
    ReplicaRun run(pour, make_cpu_backend(derive_features(pour), make_sim_params(pour)));
    const ReplicaResult r = run.run();
    SimState state;
    run.backend().store(state);
    write_checkpoint(path, scene, run.stage(), state);
    fmt::print("# pile ready: {:.3f} s poured + {:.3f} s settled, {} steps, {:.0f} s wall\n",
               r.pour_time, r.settle_time, r.steps, r.wall_seconds);
    return state;
}

/// The same pile without the fields a frictionless scene does not have.
SimState without_friction(const SimState& s) {
    SimState out = s;
    out.particles.rotation = false;
    out.particles.omega.clear();
    out.particles.torque.clear();
    out.particles.wall_history.clear();
    out.rows.history.clear();
    return out;
}

/// Touching particle-particle pairs per particle (coordination number).
double coordination(const SimState& s) {
    const ParticleStore& p = s.particles;
    int64_t touching = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int64_t k = s.rows.row_start[i]; k < s.rows.row_start[i + 1]; ++k) {
            const int32_t j = s.rows.partner[k];
            if (norm(p.position[i] - p.position[j]) < p.radius[i] + p.radius[j]) ++touching;
        }
    return static_cast<double>(touching) / std::max<std::size_t>(p.size(), 1);
}

}  // namespace

int bench_command(const BenchOptions& o) {
    const SceneDesc base = load_scene(o.scene);
    const std::string pile_path = o.pile.empty()
        ? std::filesystem::path(o.scene).stem().string() + ".pile.h5" : o.pile;
    fmt::print("# hopper CPU benchmark: {} ({} particles, D = {:.2f} d, theta = {:g} deg, "
               "dt = {:.1e} s, double)\n",
               o.scene, base.count, base.orifice_diameter / base.diameter, base.cone_angle_deg,
               base.time_step);
    const SimState pile = settled_pile(base, pile_path);
    fmt::print("# settling: {} untimed + {} timed steps on the settled pile; discharge: {} steps "
               "after opening, then {} timed\n",
               o.warmup_steps, o.steps, o.discharge_lead_steps, o.steps);
    fmt::print("| variant | threads | stage | particles | contacts/particle | rebuilds/1000 steps "
               "| us/step | particle-steps/s |\n|---|---|---|---|---|---|---|---|\n");
    for (const bool friction : {true, false}) {
        SceneDesc scene = base;
        if (!friction) scene.particle.friction = scene.wall.friction = 0;
        const Features f = derive_features(scene);
        const SimParams params = make_sim_params(scene);
        const SimState start = friction ? pile : without_friction(pile);
        for (const int threads : o.threads) {
            omp_set_num_threads(threads);
            auto backend = make_cpu_backend(f, params);
            backend->load(start);
            StepCounters c;
            backend->advance(o.warmup_steps, c);
            SimState now;
            backend->store(now);
            const double z_settle = coordination(now);
            const Timing settle = time_steps(*backend, c, o.steps);
            backend->set_baffle(false);
            backend->advance(o.discharge_lead_steps, c);
            backend->store(now);
            const double z_discharge = coordination(now);
            const Timing discharge = time_steps(*backend, c, o.steps);
            const char* name = friction ? "friction" : "frictionless";
            for (const auto& [stage, t, z] : {std::tuple{"settling", settle, z_settle},
                                              std::tuple{"discharge", discharge, z_discharge}})
                fmt::print("| {} | {} | {} | {} | {:.2f} | {:.1f} | {:.1f} | {:.3e} |\n", name,
                           threads, stage, t.particles, z, t.rebuilds_per_1000, t.us_per_step,
                           t.particle_steps_per_s);
            std::fflush(stdout);
        }
    }
    return 0;
}

}  // namespace hopper
