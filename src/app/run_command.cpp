#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "app/commands.hpp"
#include "backends/backend_factory.hpp"
#include "core/error.hpp"
#include "decomposition/decomposed_backend.hpp"
#include "decomposition/gather_state.hpp"
#include "io/checkpoint.hpp"
#include "io/discharge_curve.hpp"
#include "io/results_file.hpp"
#include "io/snapshot_writer.hpp"
#include "model/precision_check.hpp"
#include "scene/timestep_analysis.hpp"
#include "sim/progress.hpp"
#include "sim/replica_run.hpp"

namespace hopper {

void set_threads(int threads) {
    if (threads > 0) omp_set_num_threads(threads);
}

namespace {

/// --stage-snapshots: whether a check (or the end of the run) is due a snapshot besides the
/// periodic ones: when the stage has just changed (the poured pile, the settled pile at the
/// opening) and for the final state, unless a snapshot of that step was already written.
class StageSnapshots {
public:
    /// `stages`: at each stage's end; `final`: of the final state (whatever else is written).
    StageSnapshots(bool stages, bool final) : m_on(stages), m_final(stages || final) {}
    /// Every snapshot written (periodic or not) reports its step here.
    void wrote(int64_t step) { m_written = step; }
    bool due_at_check(const StageState& s) {
        const bool changed = s.stage != m_stage;
        m_stage = s.stage;
        return changed && m_on && s.counters.step != m_written;
    }
    bool due_at_end(const StageState& s) const { return m_final && s.counters.step != m_written; }

private:
    bool m_on, m_final;
    Stage m_stage = Stage::Pour;
    int64_t m_written = -1;
};

void print_row(const ReplicaResult& r) {
    if (r.reason == EndReason::Clogged)
        fmt::print("replica {}: avalanche size s = {} (clogged {:.4f} s after opening)\n",
                   r.replica, r.avalanche_size, r.clog_time);
    else if (r.censored)
        fmt::print("replica {}: {} after {} particles out (censored)\n", r.replica,
                   end_reason_name(r.reason), r.avalanche_size);
    else
        fmt::print("replica {}: stages done, {} particles in the funnel\n", r.replica,
                   r.particles_remaining);
}

/// `--replicas R`: replicas K..K+R-1 of the scene's seed through a replica pool. Over several
/// MPI ranks the replicas are dealt out by index (each rank its own pool); rank 0 writes its
/// rows as they end and the other ranks' rows when all are done, so the file holds the same
/// rows whatever the rank count.
int run_replicas(const RunOptions& o, const SceneDesc& scene, const Features& features,
                 BackendKind kind, const std::string& out, const Comm& comm) {
    if (o.checkpoint_every > 0 || !o.restart.empty())
        throw RunError("--checkpoint-every and --restart work with a single replica; drop "
                       "--replicas");
    // the CPU pool runs one replica after another (its threads work inside a replica)
    const int slots = kind == BackendKind::Cpu ? 1
                      : o.pool_size > 0 ? std::min(o.pool_size, o.replicas)
                                        : std::min(o.replicas, 1024);
    const bool writer = comm.rank() == 0;
    std::unique_ptr<ResultsFile> results;
    if (writer) results = std::make_unique<ResultsFile>(out, scene, features, /*reopen=*/false);
    std::vector<ReplicaJob> jobs;
    for (int r = 0; r < o.replicas; ++r)
        if (r % comm.size() == comm.rank())
            jobs.push_back({&scene, static_cast<uint32_t>(o.first_replica + r)});
    const std::string who = comm.size() > 1 ? fmt::format("rank {}: ", comm.rank()) : "";
    auto pool = make_replica_pool(kind, scene, std::max<int>(1, std::min<int>(slots, jobs.size())));
    const auto start = std::chrono::steady_clock::now();
    int done = 0;
    std::vector<ReplicaResult> kept;  // rows of ranks other than 0, sent at the end
    pool->run(jobs, [&](const ReplicaJob&, const ReplicaResult& r) {
        if (writer) results->append(r);
        else kept.push_back(r);
        ++done;
        if (!o.quiet) {
            fmt::print("{}", who);
            print_row(r);
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            fmt::print(stderr, "{}{} of {} replicas done, {:.0f} replicas/hour ({} backend, {} slots)\n",
                       who, done, jobs.size(), 3600 * done / std::max(s, 1e-9), pool->name(),
                       pool->slots());
        }
    });
    // the other ranks' rows, in replica order
    std::vector<char> bytes(kept.size() * sizeof(ReplicaResult));
    if (!kept.empty()) std::memcpy(bytes.data(), kept.data(), bytes.size());
    const std::vector<char> all = comm.gather(bytes);
    if (writer) {
        std::vector<ReplicaResult> others(all.size() / sizeof(ReplicaResult));
        if (!others.empty()) std::memcpy(others.data(), all.data(), all.size());
        std::sort(others.begin(), others.end(),
                  [](const ReplicaResult& a, const ReplicaResult& b) { return a.replica < b.replica; });
        for (const ReplicaResult& r : others) results->append(r);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        fmt::print("{} replicas in {:.1f} s wall on the {} backend, {} rank(s); results in {}\n",
                   o.replicas, s, pool->name(), comm.size(), out);
    }
    return kExitOk;
}

/// A restarted run (--restart) takes its state, stage and discharge curve so far from the
/// checkpoint; a fresh run leaves `curve` empty. `report` prints where it continues.
void restore_checkpoint(const RunOptions& o, const SceneDesc& scene, ReplicaRun& replica,
                        DischargeCurve& curve, bool report) {
    if (o.restart.empty()) return;
    const Checkpoint ck = read_checkpoint(o.restart, scene, &curve);
    replica.restore(ck.stage, ck.state);
    if (report)
        fmt::print(stderr, "restarted from {} at step {} ({} stage)\n", o.restart,
                   ck.stage.counters.step, stage_name(ck.stage.stage));
}

/// The backend of one replica: the plain one on a single rank; over several MPI ranks the
/// decomposed one (CPU, or one GPU per rank) on slabs along the funnel axis or the METIS map.
std::unique_ptr<Backend> replica_backend(const SceneDesc& scene, const Features& features,
                                         const SimParams& params, BackendKind kind, const Comm& comm) {
    if (comm.size() == 1) return make_backend(kind, features, params);
    if (scene.rough_floor)  // the halo exchange does not carry the glued state yet
        throw RunError(scene.path + ": funnel.floor: rough runs a replica on one rank; run it "
                       "without mpirun (a study over ranks gives each rank whole replicas)");
    OwnershipMap map = default_slab_map(params, comm.size());
    if (scene.decomposition_graph)
        map = make_graph_map(map.grid, std::vector<double>(map.grid.cells(), 1.0), comm.size());
    return make_decomposed_backend(kind, features, params, comm, map, static_cast<int>(scene.rebalance_every));
}

/// One replica, on one rank or over the ranks of `comm` (replica_backend). Rank 0 writes the
/// row, the snapshots, the checkpoints and the progress line (from totals over the ranks);
/// snapshots and checkpoints hold the whole scene in id order, gathered to rank 0, so the files
/// do not depend on the rank count.
int run_one(const RunOptions& o, const SceneDesc& scene, const Features& features, const SimParams& params,
            BackendKind kind, const std::string& out, const std::string& checkpoint_path, const Comm& comm) {
    const bool writer = comm.rank() == 0, ranks = comm.size() > 1;
    ReplicaRun replica(scene, replica_backend(scene, features, params, kind, comm), 0, comm);
    DischargeCurve curve;
    // every rank reads the whole checkpoint; each keeps the particles it owns
    restore_checkpoint(o, scene, replica, curve, /*report=*/writer);
    std::unique_ptr<ResultsFile> results;
    std::unique_ptr<SnapshotWriter> snapshots;
    if (writer) {
        results = std::make_unique<ResultsFile>(out, scene, features, /*reopen=*/!o.restart.empty());
        snapshots = std::make_unique<SnapshotWriter>(*results);
    }
    ProgressLine progress(scene, !o.quiet && writer);
    StageSnapshots stage_snapshots(o.stage_snapshots, o.final_snapshot);
    // the whole scene on rank 0 (one rank's store already is)
    const auto whole_state = [&](const Backend& b) {
        SimState mine;
        b.store(mine);
        return ranks ? gather_state(comm, mine) : mine;
    };
    RunHooks hooks;
    hooks.on_snapshot = [&](const StageState& s, const Backend& b) {
        const SimState all = whole_state(b);
        if (writer) snapshots->write(all.particles, s.counters.step, s.counters.step * scene.time_step);
        stage_snapshots.wrote(s.counters.step);
    };
    hooks.on_checkpoint = [&](const StageState& s, const Backend& b) {
        if (o.checkpoint_every <= 0 || s.counters.step % o.checkpoint_every != 0) return;
        const SimState all = whole_state(b);
        if (writer) write_checkpoint(checkpoint_path, scene, s, all, &curve);
    };
    hooks.on_check = [&](const StageState& s, const Observation& local) {
        Observation total = local;  // every rank calls this at the same step
        total.active = comm.sum(local.active);
        total.in_funnel = comm.sum(local.in_funnel);
        total.kinetic_energy = comm.sum(local.kinetic_energy);
        total.max_speed = comm.max(local.max_speed);
        if (writer) progress.update(s, total);
        curve.record(s, scene.time_step);
        if (stage_snapshots.due_at_check(s)) hooks.on_snapshot(s, replica.backend());
    };
    ReplicaResult r;
    try {
        r = replica.run(hooks);
    } catch (const UnstableRun&) {
        // keep the evidence: the state at the moment of failure as a snapshot
        progress.finish();
        hooks.on_snapshot(replica.stage(), replica.backend());  // every rank stops at the same step
        if (writer) {
            curve.write(results->handle());
            fmt::print(stderr, "the failing state is snapshot {} in {}\n", replica.stage().counters.step, out);
        }
        throw;
    }
    progress.finish();
    if (stage_snapshots.due_at_end(replica.stage())) hooks.on_snapshot(replica.stage(), replica.backend());
    if (!writer) return kExitOk;
    results->append(r);
    curve.write(results->handle());
    if (r.reason == EndReason::Clogged)
        fmt::print("avalanche size s = {} (clogged {:.4f} s after opening)\n", r.avalanche_size,
                   r.clog_time);
    else if (r.censored)
        fmt::print("no clog: {} after {} particles out (censored)\n", end_reason_name(r.reason),
                   r.avalanche_size);
    else
        fmt::print("stages done: {} particles in the funnel\n", r.particles_remaining);
    const std::string where =
        ranks ? fmt::format(" on {} ranks ({})", comm.size(),
                            scene.decomposition_graph ? "METIS map" : "slabs along the funnel axis")
              : "";
    fmt::print("pour {:.4f} s, settle {:.4f} s{}, discharge {:.4f} s simulated; {} steps in "
               "{:.1f} s wall{}; results in {}\n",
               r.pour_time, r.settle_time, r.settled ? "" : " (settle time limit)",
               r.discharge_time, r.steps, r.wall_seconds, where, out);
    if (!o.quiet && !ranks)
        fmt::print("where the wall time went ({} backend, {} thread{}):\n{}", replica.backend().name(),
                   omp_get_max_threads(), omp_get_max_threads() == 1 ? "" : "s",
                   describe_stage_profile(replica.profile()));
    return kExitOk;
}

}  // namespace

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
    fmt::print(stderr, "{}", precision_warning(scene));
    if (!scene.initial_overlaps.empty()) fmt::print(stderr, "note: {}: {}\n", scene.path, scene.initial_overlaps);
    if (o.checkpoint_every % scene.check_every != 0)
        throw RunError(fmt::format("--checkpoint-every {} must be a multiple of the scene's "
                                   "output.check_every ({})",
                                   o.checkpoint_every, scene.check_every));
    const std::string out =
        o.out.empty() ? std::filesystem::path(o.scene).stem().string() + ".h5" : o.out;
    const Comm& comm = world_comm();
    if (comm.rank() == 0 && o.restart.empty() && !o.overwrite && std::filesystem::exists(out))
        throw RunError(out + " exists and holds earlier results; choose another --out or pass "
                             "--overwrite to replace it");
    const std::string checkpoint_path = out.substr(0, out.rfind('.')) + ".checkpoint.h5";

    const Features features = derive_features(scene);
    const SimParams params = make_sim_params(scene);
    const BackendKind kind = parse_backend(o.backend);
    if (kind == BackendKind::Cuda && cuda_device_count() == 0)
        throw RunError("--backend cuda: no CUDA device is visible (check nvidia-smi and "
                       "CUDA_VISIBLE_DEVICES)");
    if (kind == BackendKind::Cuda && comm.size() > 1) select_gpu_of_rank(comm.rank());
    if (o.replicas > 1 || o.first_replica > 0)
        return run_replicas(o, scene, features, kind, out, comm);
    return run_one(o, scene, features, params, kind, out, checkpoint_path, comm);
}

}  // namespace hopper
