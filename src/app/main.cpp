#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <map>
#include <string>

#include "app/commands.hpp"
#include "core/build_id.hpp"
#include "core/error.hpp"

using namespace hopper;

namespace {

/// "k/K" with 0 <= k < K; false if it is not.
bool parse_shard(const std::string& text, int& shard, int& shards) {
    const std::size_t slash = text.find('/');
    try {
        std::size_t used_k = 0, used_n = 0;
        if (slash != std::string::npos) {
            shard = std::stoi(text.substr(0, slash), &used_k);
            shards = std::stoi(text.substr(slash + 1), &used_n);
        }
        if (slash != std::string::npos && used_k == slash && used_n == text.size() - slash - 1 &&
            shards >= 1 && shard >= 0 && shard < shards)
            return true;
    } catch (const std::exception&) {
    }
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"hopper: DEM simulation of granular discharge and clogging in 3-D funnels"};
    app.require_subcommand(1);
    app.set_version_flag("--version", build_id());

    RunOptions run;
    CLI::App* run_cmd = app.add_subcommand("run", "run one replica of a scene: pour, settle, open, "
                                                  "discharge until the first clog");
    run_cmd->add_option("scene", run.scene, "scene file (YAML, see input/SCHEMA.md)")->required();
    run_cmd->add_option("--out,-o", run.out, "results file (HDF5); default <scene name>.h5");
    run_cmd->add_option("--threads,-t", run.threads, "CPU threads (default: all cores)")
        ->check(CLI::NonNegativeNumber);
    run_cmd->add_option("--checkpoint-every", run.checkpoint_every,
                        "write <out>.checkpoint.h5 every this many steps (a multiple of "
                        "output.check_every)")
        ->check(CLI::NonNegativeNumber);
    run_cmd->add_option("--restart", run.restart, "continue from this checkpoint")
        ->check(CLI::ExistingFile);
    run_cmd->add_flag("--quiet,-q", run.quiet, "no progress line");
    run_cmd->add_flag("--stage-snapshots", run.stage_snapshots,
                      "also write a snapshot when each stage ends (the poured pile, the settled pile at "
                      "the opening) and of the final state");
    bool no_final_snapshot = false;
    run_cmd->add_flag("--no-final-snapshot", no_final_snapshot,
                      "write no snapshot of the final state (written by default: tools/render RUN.h5 "
                      "shows the arch of the clog)");
    run_cmd->add_flag("--overwrite", run.overwrite, "replace the results file if it exists");
    run_cmd->add_option("--backend,-b", run.backend, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
    run_cmd->add_option("--replicas,-r", run.replicas,
                        "run R replicas of the scene's seed (indices from --first-replica), each to its first clog, one "
                        "result row each")
        ->check(CLI::PositiveNumber);
    run_cmd->add_option("--first-replica", run.first_replica,
                        "index of the first replica (to split an ensemble over several runs)")
        ->check(CLI::NonNegativeNumber);
    run_cmd->add_option("--pool-size", run.pool_size,
                        "replicas advanced at once (default: all of them, at most 1024)")
        ->check(CLI::NonNegativeNumber);

    std::string info_scene;
    CLI::App* info_cmd = app.add_subcommand("info", "print the derived feature set, the time-step "
                                                    "analysis and the memory estimate of a scene");
    info_cmd->add_option("scene", info_scene, "scene file")->required();
    int info_threads = 0;
    info_cmd->add_option("--threads,-t", info_threads, "CPU threads for the cost of a replica (default: all cores)")
        ->check(CLI::NonNegativeNumber);

    BenchOptions bench;
    CLI::App* bench_cmd = app.add_subcommand("bench", "benchmark tables: settling and discharge of "
                                                      "a scene (CPU: with and without friction; "
                                                      "CUDA: also the replica pool)");
    bench_cmd->add_option("--backend,-b", bench.backend, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
    bench_cmd->add_option("--replicas", bench.replicas, "replica pool sizes to time (cuda)");
    bench_cmd->add_option("--large", bench.large_scenes,
                          "large scenes to time one at a time from a settled lattice (cuda)")
        ->check(CLI::ExistingFile);
    bench_cmd->add_flag("--decomposition", bench.decomposition,
                        "time one scene decomposed over the MPI ranks (run under mpirun), with "
                        "slabs and with the METIS map, from a lattice pile");
    bench_cmd->add_flag("--accuracy", bench.accuracy,
                        "accuracy against cost: time step and stiffness settings against the "
                        "small-time-step reference (impacts, oblique impact, settled pile)");
    bench_cmd->add_option("--dt-fractions", bench.dt_fractions, "time steps to compare, in t_R");
    bench_cmd->add_option("--precisions", bench.precisions, "precision modes to compare (double, mixed, float); default: the scene's (accuracy: double)")
        ->check(CLI::IsMember({"double", "mixed", "float"}));
    bench_cmd->add_option("--stiffness-scales", bench.stiffness_scales,
                          "young_modulus_scale values to compare");
    bench_cmd->add_option("--reference-dt", bench.reference_dt_fraction,
                          "the reference time step, in t_R");
    bench_cmd->add_option("--csv", bench.csv, "also write the accuracy table to this CSV file");
    bench_cmd->add_flag("--discharge", bench.accuracy_discharge,
                        "accuracy: also the steady discharge rate of a D = 6 d hopper (2,000 spheres; slow)");
    bench_cmd->add_flag("!--no-pile", bench.accuracy_pile,
                        "accuracy: leave out the settled pile (its balance and the cost columns)");
    bench_cmd->add_option("--scene", bench.scene, "scene to benchmark")->check(CLI::ExistingFile);
    bench_cmd->add_flag("--replica", bench.replica,
                        "CPU: whole replicas of the scene (one per --threads value), each with where its "
                        "wall time went: stages, steps, rebuilds, checks, insertions, neighbours");
    bench_cmd->add_flag("--settling-only", bench.settling_only,
                        "CPU: time only the settling pile with friction (the peer benchmark, bench/peers)");
    bench_cmd->add_option("--threads", bench.threads, "thread counts to compare");
    bench_cmd->add_option("--steps", bench.steps, "timed steps per measurement");
    bench_cmd->add_option("--warmup", bench.warmup_steps, "untimed steps before each measurement");
    bench_cmd->add_option("--discharge-lead", bench.discharge_lead_steps,
                          "steps between opening and the timed discharge steps");
    bench_cmd->add_option("--pile", bench.pile,
                          "settled pile to start from (made by pouring the scene once and kept "
                          "for later runs); default <scene name>.pile.h5");

    StudyOptions study;
    CLI::App* study_cmd = app.add_subcommand(
        "study", "run a study: every configuration of a sweep, many replicas each, into one "
                 "resumable results file (started again, it continues where it stopped)");
    study_cmd->add_option("study", study.study, "study file (YAML, see input/STUDY_SCHEMA.md)")
        ->required()
        ->check(CLI::ExistingFile);
    study_cmd->add_option("--out,-o", study.out, "results file (HDF5); default <study name>.h5");
    study_cmd->add_option("--backend,-b", study.backend, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
    study_cmd->add_option("--pool-size", study.pool_size,
                          "replicas advanced at once on the GPU (default: up to 1024)")
        ->check(CLI::NonNegativeNumber);
    study_cmd->add_option("--threads,-t", study.threads, "CPU threads (default: all cores)")
        ->check(CLI::NonNegativeNumber);
    study_cmd->add_option("--progress-every", study.progress_every, "seconds between progress reports")
        ->check(CLI::PositiveNumber);
    study_cmd->add_option("--wall-time", study.wall_time,
                          "stop after this long (seconds, or with a unit: 90m, 2h); replicas that "
                          "would not end in time are not started, the rest are saved to continue")
        ->transform(CLI::AsNumberWithUnit(std::map<std::string, double>{{"s", 1}, {"m", 60}, {"h", 3600}}))
        ->check(CLI::PositiveNumber);
    study_cmd->add_flag("--quiet,-q", study.quiet, "no progress reports");
    study_cmd->add_flag("--accept-build", study.accept_build,
                        "continue a results file written by another build of hopper (for a change "
                        "proven not to move any trajectory); the file lists every build that wrote rows");

    study_cmd->add_flag("--plan", study.plan,
                        "print what the study left to run will cost (per configuration, on this CPU at "
                        "--threads, and on a GPU of known rate), run nothing");
    std::string shard;
    study_cmd->add_option("--shard", shard,
                          "k/K: run only the replica indices r with r mod K = k, into a results file "
                          "of its own (default <study name>.shard-k-of-K.h5); hopper merge joins them");

    MergeOptions merge;
    CLI::App* merge_cmd = app.add_subcommand(
        "merge", "join results files of one study (shards, or runs on separate machines) into "
                 "one: the file one uninterrupted run gives");
    merge_cmd->add_option("out", merge.out, "the merged results file")->required();
    merge_cmd->add_option("inputs", merge.inputs, "results files of the same study")->required()
        ->check(CLI::ExistingFile);
    merge_cmd->add_flag("--accept-build", merge.accept_build,
                        "join files written by different builds (for a change proven not to move any "
                        "trajectory); the merged file lists every build");
    merge_cmd->add_flag("--overwrite", merge.overwrite, "replace the output if it exists");

    CLI11_PARSE(app, argc, argv);
    try {
        if (*run_cmd) {
            run.final_snapshot = !no_final_snapshot;
            return run_command(run);
        }
        if (*info_cmd) return info_command(info_scene, info_threads);
        if (*bench_cmd) return bench_command(bench);
        if (*study_cmd) {
            if (!shard.empty() && !parse_shard(shard, study.shard, study.shards)) {
                std::fprintf(stderr, "error: --shard %s: expected k/K with 0 <= k < K (e.g. 0/4)\n",
                             shard.c_str());
                return kExitUsage;
            }
            return study_command(study);
        }
        if (*merge_cmd) return merge_command(merge);
    } catch (const SceneError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitScene;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitRunError;
    }
    return kExitUsage;
}
