#include <chrono>

#include "sim/backend_factory.hpp"
#include "sim/replica_run.hpp"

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

        for (const std::size_t k : order) {
            const ReplicaJob& job = jobs[k];
            if (suspension && suspension->requested && suspension->requested()) {
                suspension->save(PoolImage{name(), {PoolImage::Slot{}}, {}, {}});
                return false;
            }
            if (k != resumed && suspension && !suspension->admits(job.configuration))
                return false;  // drained: a wall-time budget that this replica would outlast
            const SceneDesc& scene = *job.scene;
            ReplicaRun run(scene, make_cpu_backend(derive_features(scene), make_sim_params(scene)),
                           job.replica);
            double before = 0;  // wall seconds spent before the suspension
            if (k == resumed) {
                run.restore(image->replicas[0].stage, image->replicas[0].state);
                before = image->slots[0].wall_seconds;
            }
            const Clock::time_point start = Clock::now();
            RunHooks hooks;
            if (suspension && suspension->requested)
                hooks.suspend = [&](const StageState& stage, const Backend& backend) {
                    if (!suspension->requested()) return false;
                    const std::chrono::duration<double> wall = Clock::now() - start;
                    PoolImage out{name(), {{job.configuration, job.replica, before + wall.count()}}, {}, {}};
                    out.replicas.push_back({stage, {}});
                    backend.store(out.replicas[0].state);
                    suspension->save(out);
                    return true;
                };
            ReplicaResult row = run.run(hooks);
            if (run.stage().stage != Stage::Done) return false;
            row.wall_seconds += before;
            on_result(job, row);
        }
        return true;
    }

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
