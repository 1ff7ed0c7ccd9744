#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <map>
#include <optional>

#include "app/commands.hpp"
#include "backends/backend_factory.hpp"
#include "core/build_id.hpp"
#include "core/error.hpp"
#include "io/hdf5_handle.hpp"
#include "io/pool_image_file.hpp"
#include "io/results_file.hpp"
#include "io/study_file.hpp"
#include "model/precision_check.hpp"
#include "study/avalanche_mean.hpp"
#include "study/study.hpp"
#include "study/study_cost.hpp"
#include "study/study_plan.hpp"
#include "study/wall_time_budget.hpp"

namespace hopper {

namespace {

using Clock = std::chrono::steady_clock;

/// The replicas of each configuration this run is to make: those of its shard.
int64_t per_configuration(const StudyDesc& st, const StudyOptions& o) {
    return (st.replicas - o.shard + o.shards - 1) / o.shards;
}

/// Set by SIGTERM or SIGINT: the replica pool saves its replicas in flight and returns. A
/// second Ctrl-C ends the program at once (the handler puts the default one back); a repeated
/// SIGTERM is the same request (`timeout` sends it to the command and again to its process
/// group, batch systems may repeat it), so it keeps the handler: SIGKILL is the way to force.
volatile std::sig_atomic_t g_suspend_requested = 0;

void request_suspension(int signal) {
    g_suspend_requested = 1;
    if (signal == SIGINT) std::signal(SIGINT, SIG_DFL);
}

void install_suspend_handlers() {
    g_suspend_requested = 0;
    std::signal(SIGTERM, request_suspension);
    std::signal(SIGINT, request_suspension);
}

/// Per configuration: replicas done / total, replicas per hour in this session, ETA, the mean
/// avalanche size of the clogged replicas with its standard error, and the censored count;
/// with censored replicas also the mean that counts their escapes (censored_mean).
class StudyProgress {
public:
    /// `per_configuration`: the replicas of each configuration this run is to make (a shard's).
    StudyProgress(const StudyDesc& st, const std::vector<ReplicaResult>& known, int64_t per_configuration)
        : m_study(st), m_start(Clock::now()), m_known_at_start(known.size()),
          m_per_configuration(per_configuration) {}

    void report(const std::vector<ReplicaResult>& rows) const {
        const double hours = std::chrono::duration<double>(Clock::now() - m_start).count() / 3600;
        const double new_rows = static_cast<double>(rows.size() - m_known_at_start);
        const double rate = hours > 0 ? new_rows / hours : 0;  // replicas per hour, whole study
        struct Sums {
            int64_t done = 0, censored = 0, clogged = 0;
            double s = 0, s2 = 0;
            double censored_escapes = 0;  ///< particles out of the censored replicas
        };
        std::map<int, Sums> per;
        for (const ReplicaResult& r : rows) {
            Sums& x = per[r.configuration];
            ++x.done;
            if (r.censored) {
                ++x.censored;
                x.censored_escapes += static_cast<double>(std::max<int64_t>(r.avalanche_size, 0));
            } else {
                ++x.clogged;
                x.s += static_cast<double>(r.avalanche_size);
                x.s2 += static_cast<double>(r.avalanche_size) * r.avalanche_size;
            }
        }
        const int64_t total = m_per_configuration * static_cast<int64_t>(m_study.configurations.size());
        const int64_t left = total - static_cast<int64_t>(rows.size());
        fmt::print(stderr, "study {}: {} of {} replicas, {:.0f} replicas/hour, ETA {}\n",
                   m_study.path, rows.size(), total, rate,
                   rate > 0 ? fmt::format("{:.2f} h", left / rate) : std::string("-"));
        for (const StudyConfiguration& c : m_study.configurations) {
            const Sums& x = per[c.index];
            std::string mean = "-";
            if (x.clogged > 1) {
                const double m = x.s / x.clogged;
                const double var = (x.s2 - x.clogged * m * m) / (x.clogged - 1);
                mean = fmt::format("{:.2f} +- {:.2f}", m, std::sqrt(std::max(var, 0.0) / x.clogged));
            }
            if (x.censored > 0 && x.clogged > 0) {  // the clogged alone are the short avalanches
                const MeanWithError all = censored_mean(x.s + x.censored_escapes, x.clogged);
                mean = fmt::format("{:.2f} +- {:.2f} with the censored replicas' escapes, {} over "
                                   "the clogged alone", all.mean, all.error, mean);
            }
            fmt::print(stderr, "  [{}] {}: {} / {}, <s> = {} ({} censored)\n", c.index, c.label,
                       x.done, m_per_configuration, mean, x.censored);
        }
    }

private:
    const StudyDesc& m_study;
    Clock::time_point m_start;
    std::size_t m_known_at_start;
    int64_t m_per_configuration;
};

}  // namespace

int study_command(const StudyOptions& o) {
    set_threads(o.threads);
    const StudyDesc st = load_study(o.study);
    const std::string stem = std::filesystem::path(o.study).stem().string();
    const std::string out = !o.out.empty() ? o.out
                            : o.shards > 1 ? fmt::format("{}.shard-{}-of-{}.h5", stem, o.shard, o.shards)
                                           : stem + ".h5";
    const Comm& comm = world_comm();
    const BackendKind kind = parse_backend(o.backend);
    if (kind == BackendKind::Cuda && cuda_device_count() == 0)
        throw RunError("--backend cuda: no CUDA device is visible (check nvidia-smi)");
    if (kind == BackendKind::Cuda && comm.size() > 1) select_gpu_of_rank(comm.rank());
    const bool writer = comm.rank() == 0;
    if (writer)
        for (const StudyConfiguration& c : st.configurations) {
            if (!c.scene.initial_overlaps.empty())
                fmt::print(stderr, "note: {}: {}\n", c.scene.path, c.scene.initial_overlaps);
            const std::string warning = precision_warning(c.scene);
            if (!warning.empty()) {
                fmt::print(stderr, "{}", warning);  // the first configuration that needs it says it
                break;
            }
        }
    if (o.plan) {  // what is left, from the results file's rows if it exists; nothing written
        std::vector<ReplicaResult> known;
        if (std::filesystem::exists(out)) {
            H5Handle f = h5_open_file(out, false);
            if (!h5_has_attribute(f, "study_text") || h5_read_string_attribute(f, "study_text") != st.text)
                throw RunError(out + " holds results of a different study (the study text differs)");
            known = read_results(f);
        }
        if (writer) fmt::print("{}", describe_study_cost(st, known, per_configuration(st, o), o.threads));
        return kExitOk;
    }
    StudyFile file(out, st, comm.rank(), writer, 5.0, o.accept_build);
    StudyProgress progress(st, file.rows(), per_configuration(st, o));
    if (writer && !file.rows().empty())
        fmt::print(stderr, "resuming {}: {} replicas already done\n", out, file.rows().size());

    const StudyPlan plan = plan_study(st, o.shard, o.shards, comm.rank(), comm.size(),
                                      [&](int configuration, int64_t r) { return file.done(configuration, r); });
    if (writer && plan.pack_groups > 0 && !o.quiet)
        fmt::print(stderr, "shared packs: {} configurations open the same settled pack per replica "
                   "(flat bottom, only the orifice or the discharge differs)\n", plan.sharing_configurations);

    // replicas in flight saved by a suspended run of this study on this rank
    const std::string inflight = fmt::format("{}.rank{}.inflight.h5", out, comm.rank());
    auto fingerprint = [&](const std::string& key) {
        return fmt::format("study {:016x}, {}, backend {}, pool {}", file.study_hash(), build_id(),
                           o.backend, key);
    };
    std::optional<PoolImage> saved;
    std::string saved_key;
    if (std::filesystem::exists(inflight)) {
        std::string why;
        for (const std::string& key : plan.pool_order) {
            if ((saved = read_pool_image(inflight, fingerprint(key), why))) {
                saved_key = key;
                break;
            }
        }
        if (saved)
            fmt::print(stderr, "continuing the replicas in flight saved in {}\n", inflight);
        else
            fmt::print(stderr, "ignoring {} ({}): its replicas start again\n", inflight,
                       why.empty() ? "no replica pool of this study" : why);
        std::filesystem::remove(inflight);  // in memory now; a later suspension writes anew
    }
    install_suspend_handlers();

    const Clock::time_point run_start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - run_start).count(); };
    WallTimeBudget budget(o.wall_time, file.rows());
    bool draining = false;  // said once
    auto admit = [&](int configuration) {
        if (budget.admits(configuration, elapsed())) return true;
        if (!draining && writer && !o.quiet)
            fmt::print(stderr, "wall-time budget: {:.0f} of {:.0f} s left, a replica takes about "
                       "{:.0f} s: no new replicas, the pool drains\n",
                       o.wall_time - elapsed(), o.wall_time, budget.expected_seconds(configuration));
        draining = true;
        return false;
    };

    auto last_report = Clock::now();
    bool suspended = false;
    for (const std::string& key : plan.pool_order) {
        const std::vector<ReplicaJob>& jobs = plan.pools.at(key);
        const PoolImage* resume = saved && key == saved_key ? &*saved : nullptr;
        const int64_t wanted = o.pool_size > 0 ? o.pool_size : 1024;
        const int slots = kind == BackendKind::Cpu ? 1
                          : resume ? static_cast<int>(resume->slots.size())
                                   : static_cast<int>(std::min<int64_t>(jobs.size(), wanted));
        auto pool = make_replica_pool(kind, *jobs.front().scene, std::max(1, slots));
        Suspension suspension;
        suspension.resume = resume;
        suspension.requested = [&] { return g_suspend_requested != 0 || budget.spent(elapsed()); };
        suspension.admit = admit;
        suspension.save = [&](const PoolImage& image) {
            write_pool_image(inflight, fingerprint(key), image);
        };
        const bool finished = pool->run(jobs, [&](const ReplicaJob& job, const ReplicaResult& result) {
            ReplicaResult r = result;
            r.configuration = job.configuration;
            file.append(r);
            budget.finished(r);
            const std::chrono::duration<double> since = Clock::now() - last_report;
            if (writer && !o.quiet && since.count() >= o.progress_every) {
                progress.report(file.rows());
                last_report = Clock::now();
            }
        }, &suspension);
        if (!finished) {
            suspended = true;
            break;
        }
    }
    if (!writer) file.finish();
    comm.barrier();  // every rank's journal is complete
    const int64_t total = per_configuration(st, o) * static_cast<int64_t>(st.configurations.size());
    if (writer) {
        file.finish();
        if (!o.quiet) progress.report(file.rows());
        if (!suspended)
            fmt::print("study done: {} configurations x {} replicas{}; results in {}\n",
                       st.configurations.size(), per_configuration(st, o),
                       o.shards > 1 ? fmt::format(" (shard {}/{})", o.shard, o.shards) : "", out);
    }
    if (!suspended) return kExitOk;
    if (writer)
        fmt::print("study suspended: {} of {} replicas done, in {}; {}; run the same command to "
                   "continue\n", file.rows().size(), total, out,
                   std::filesystem::exists(inflight) ? "the replicas in flight are saved in " + inflight
                                                     : std::string("no replica was in flight"));
    return kExitSuspended;
}

}  // namespace hopper
