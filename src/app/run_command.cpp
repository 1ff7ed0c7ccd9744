#include <fmt/format.h>
#include <omp.h>

#include <filesystem>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/results_file.hpp"
#include "io/snapshot_writer.hpp"
#include "model/timestep_analysis.hpp"
#include "sim/progress.hpp"
#include "sim/replica_run.hpp"

namespace hopper {

void set_threads(int threads) {
    if (threads > 0) omp_set_num_threads(threads);
}

int run_command(const RunOptions& o) {
    set_threads(o.threads);
    const SceneDesc scene = load_scene(o.scene);
    const TimestepAnalysis ts = analyse_timestep(scene);
    if (ts.coarse())
        fmt::print(stderr,
                   "warning: {}: time step {:.3e} s resolves a collision in only {:.1f} steps "
                   "(t_c = {:.3e} s at {:.2f} m/s); results are coarse (see hopper info)\n",
                   scene.path, scene.time_step, ts.steps_per_collision,
                   std::min(ts.contact_time_pp, ts.contact_time_pw), ts.impact_speed);
    if (o.checkpoint_every % scene.check_every != 0)
        throw RunError(fmt::format("--checkpoint-every {} must be a multiple of the scene's "
                                   "output.check_every ({})",
                                   o.checkpoint_every, scene.check_every));
    const std::string out =
        o.out.empty() ? std::filesystem::path(o.scene).stem().string() + ".h5" : o.out;
    if (o.restart.empty() && !o.overwrite && std::filesystem::exists(out))
        throw RunError(out + " exists and holds earlier results; choose another --out or pass "
                             "--overwrite to replace it");
    const std::string checkpoint_path = out.substr(0, out.rfind('.')) + ".checkpoint.h5";

    const Features features = derive_features(scene);
    const SimParams params = make_sim_params(scene);
    ReplicaRun replica(scene, make_cpu_backend(features, params));
    if (!o.restart.empty()) {
        const Checkpoint ck = read_checkpoint(o.restart, scene);
        replica.restore(ck.stage, ck.state);
        fmt::print(stderr, "restarted from {} at step {} ({} stage)\n", o.restart,
                   ck.stage.counters.step, stage_name(ck.stage.stage));
    }
    ResultsFile results(out, scene, features, /*reopen=*/!o.restart.empty());
    SnapshotWriter snapshots(results);
    ProgressLine progress(scene, !o.quiet);

    RunHooks hooks;
    hooks.on_check = [&](const StageState& s, const Observation& obs) { progress.update(s, obs); };
    hooks.on_snapshot = [&](const StageState& s, const Backend& b) {
        SimState state;
        b.store(state);
        snapshots.write(state.particles, s.counters.step, s.counters.step * scene.time_step);
    };
    hooks.on_checkpoint = [&](const StageState& s, const Backend& b) {
        if (o.checkpoint_every <= 0 || s.counters.step % o.checkpoint_every != 0) return;
        SimState state;
        b.store(state);
        write_checkpoint(checkpoint_path, scene, s, state);
    };
    ReplicaResult r;
    try {
        r = replica.run(hooks);
    } catch (const UnstableRun&) {
        // keep the evidence: the state at the moment of failure as a snapshot
        progress.finish();
        hooks.on_snapshot(replica.stage(), replica.backend());
        fmt::print(stderr, "the failing state is snapshot {} in {}\n", replica.stage().counters.step, out);
        throw;
    }
    progress.finish();
    results.append(r);

    if (r.reason == EndReason::Clogged)
        fmt::print("avalanche size s = {} (clogged {:.4f} s after opening)\n", r.avalanche_size,
                   r.clog_time);
    else if (r.censored)
        fmt::print("no clog: {} after {} particles out (censored)\n", end_reason_name(r.reason),
                   r.avalanche_size);
    else
        fmt::print("stages done: {} particles in the funnel\n", r.particles_remaining);
    fmt::print("pour {:.4f} s, settle {:.4f} s{}, discharge {:.4f} s simulated; {} steps in "
               "{:.1f} s wall; results in {}\n",
               r.pour_time, r.settle_time, r.settled ? "" : " (settle time limit)",
               r.discharge_time, r.steps, r.wall_seconds, out);
    return kExitOk;
}

}  // namespace hopper
