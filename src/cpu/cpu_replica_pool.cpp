#include "sim/backend_factory.hpp"
#include "sim/replica_run.hpp"

namespace hopper {

namespace {

/// The CPU's replica pool: one replica after another, each through ReplicaRun (the threads
/// work inside a replica). It gives the reference rows the CUDA pool is compared with.
class CpuReplicaPool final : public ReplicaPool {
public:
    CpuReplicaPool(const SceneDesc& base, int slots)
        : m_features(derive_features(base)), m_params(make_sim_params(base)), m_slots(slots) {}

    std::string name() const override { return "cpu"; }
    int slots() const override { return m_slots; }

    void run(const std::vector<ReplicaJob>& jobs, const ResultFn& on_result) override {
        for (const ReplicaJob& job : jobs) {
            const SceneDesc& scene = *job.scene;
            ReplicaRun run(scene, make_cpu_backend(derive_features(scene), make_sim_params(scene)),
                           job.replica);
            on_result(job, run.run());
        }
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
