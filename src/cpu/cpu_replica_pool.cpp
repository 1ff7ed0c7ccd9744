#include <chrono>

#include <optional>

#include "backends/backend_factory.hpp"
#include "sim/replica_run.hpp"
#include "sim/shared_packs.hpp"

namespace hopper {

namespace {

using Clock = std::chrono::steady_clock;

/// The CPU's replica pool: one replica after another, each through ReplicaRun (the threads
/// work inside a replica). It gives the reference rows the CUDA pool is compared with.
class CpuReplicaPool final : public ReplicaPool {
public:
    CpuReplicaPool(const SceneDesc& base, int slots)
        : m_features(derive_features(base)), m_params(make_sim_params(base)), m_slots(slots) {}

    std::string name() const override { return "cpu"; }
    int slots() const override { return m_slots; }

    bool run(const std::vector<ReplicaJob>& jobs, const ResultFn& on_result,
             const Suspension* suspension) override {
        // a suspended replica goes first, from its snapshot
        const PoolImage* image = suspension ? suspension->resume : nullptr;
        const std::size_t resumed =
            image && !image->replicas.empty() ? job_index(jobs, image->slots.at(0)) : jobs.size();
        std::vector<std::size_t> order;
        if (resumed < jobs.size()) order.push_back(resumed);
        for (std::size_t k = 0; k < jobs.size(); ++k)
            if (k != resumed) order.push_back(k);
        SharedPacks packs(jobs);
        m_pours = 0;

        for (const std::size_t k : order) {
            const ReplicaJob& job = jobs[k];
            if (suspension && suspension->requested && suspension->requested()) {
                suspension->save(PoolImage{name(), {PoolImage::Slot{}}, {}, {}});
                return false;
            }
            if (k != resumed && suspension && !suspension->admits(job.configuration))
                return false;  // drained: a wall-time budget that this replica would outlast
            const ReplicaSnapshot* from = k == resumed ? &image->replicas[0] : nullptr;
            double before = k == resumed ? image->slots[0].wall_seconds : 0;  // spent earlier
            // a job of a pack group opens its group's pack, pouring it first if nobody has
            // (a suspended job still in its pour and settling continues the pack's)
            std::optional<ReplicaSnapshot> opened;
            const bool discharging_when_saved = from && from->stage.stage == Stage::Discharge;
            if (job.pack_scene && discharging_when_saved) {
                packs.release(job);  // it opened its pack before the suspension
            } else if (job.pack_scene) {
                if (packs.need(job) != SharedPacks::Need::Open) {
                    packs.pouring(job);
                    ++m_pours;
                    ReplicaSnapshot pack;
                    double pour_wall = 0;
                    if (!run_one(job, *job.pack_scene, from, before, suspension, pack, pour_wall))
                        return false;
                    packs.settled(job, std::move(pack), pour_wall);
                    before = 0;
                }
                double share = 0;
                opened = packs.take(job, share);
                before += share;
                from = &*opened;
            } else if (!from) {
                ++m_pours;
            }
            ReplicaSnapshot end;
            double wall = 0;
            if (!run_one(job, *job.scene, from, before, suspension, end, wall, opened.has_value()))
                return false;
            ReplicaResult row = make_result(end.stage, job.scene->time_step, job.scene->seed,
                                            job.replica, m_last_in_funnel, wall);
            on_result(job, row);
        }
        return true;
    }

    int64_t pours() const override { return m_pours; }

    void load_all(const SimState& state, bool baffle_closed) override {
        m_backends.clear();
        for (int s = 0; s < m_slots; ++s) {
            m_backends.push_back(make_cpu_backend(m_features, m_params));
            m_backends.back()->set_baffle(baffle_closed);
            m_backends.back()->load(state);
        }
        m_counters.assign(m_slots, StepCounters{});
    }

    void advance_all(int64_t steps) override {
        for (int s = 0; s < m_slots; ++s) m_backends[s]->advance(steps, m_counters[s]);
    }

private:
    /// Runs one replica of `scene` (from the snapshot `from`, else from its pour; with
    /// `open_pack`, `from` is a shared pack that it opens) to its end
    /// and leaves its final stage state and particles in `end`, the wall seconds in `wall`
    /// (with `before`); false when the pool was asked to suspend (the image is saved).
    bool run_one(const ReplicaJob& job, const SceneDesc& scene, const ReplicaSnapshot* from,
                 double before, const Suspension* suspension, ReplicaSnapshot& end, double& wall,
                 bool open_pack = false) {
        ReplicaRun run(scene, make_cpu_backend(derive_features(scene), make_sim_params(scene)),
                       job.replica);
        if (from && open_pack) run.open_settled(*from);
        else if (from) run.restore(from->stage, from->state);
        const Clock::time_point start = Clock::now();
        auto seconds = [&] { return before + std::chrono::duration<double>(Clock::now() - start).count(); };
        RunHooks hooks;
        if (suspension && suspension->requested)
            hooks.suspend = [&](const StageState& stage, const Backend& backend) {
                if (!suspension->requested()) return false;
                PoolImage out{name(), {{job.configuration, job.replica, seconds()}}, {}, {}};
                out.replicas.push_back({stage, {}});
                backend.store(out.replicas[0].state);
                suspension->save(out);
                return true;
            };
        const ReplicaResult row = run.run(hooks);
        if (run.stage().stage != Stage::Done) return false;
        end.stage = run.stage();
        run.backend().store(end.state);
        m_last_in_funnel = row.particles_remaining;
        wall = seconds();
        return true;
    }

    int64_t m_pours = 0;
    int64_t m_last_in_funnel = 0;
    Features m_features;
    SimParams m_params;
    int m_slots;
    std::vector<std::unique_ptr<Backend>> m_backends;
    std::vector<StepCounters> m_counters;
};

}  // namespace

std::unique_ptr<ReplicaPool> make_cpu_replica_pool(const SceneDesc& base, int slots) {
    return std::make_unique<CpuReplicaPool>(base, slots);
}

}  // namespace hopper
