#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "backends/backend_factory.hpp"
#include "core/error.hpp"
#include "cuda/device_engine.hpp"
#include "sim/closed_energy_watchdog.hpp"
#include "sim/pool_key.hpp"
#include "sim/pour.hpp"
#include "sim/replica_run.hpp"
#include "sim/run_limits.hpp"
#include "sim/shared_packs.hpp"

namespace hopper {

namespace {

using Clock = std::chrono::steady_clock;

/// The replica pool on one GPU: R device-driven slots of a DeviceEngine. Each slot runs its
/// replica's pour plan and stage machine on the device; the host reads the slots' status every
/// few hundred steps, emits the rows of replicas that ended and refills their slots with the
/// next jobs, so the GPU stays full (continuous batching).
template <class FS>
class CudaReplicaPool final : public ReplicaPool {
public:
    CudaReplicaPool(const SceneDesc& base, int slots)
        : m_base(base), m_params(make_sim_params(base)),
          m_shared(shared_params(base)), m_engine(m_params, slots, base.check_every) {}

    std::string name() const override { return "cuda"; }
    int slots() const override { return m_engine.slots(); }

    bool run(const std::vector<ReplicaJob>& jobs, const ResultFn& on_result,
             const Suspension* suspension) override {
        const int R = m_engine.slots();
        std::vector<int64_t> job_of(R, -1);
        std::vector<bool> pouring_pack(R, false);  // the slot pours its job's shared pack
        std::vector<double> wall_before(R, 0);  // seconds spent on a slot's job before a resume
        std::vector<Clock::time_point> started(R, Clock::now());
        std::vector<bool> taken(jobs.size(), false);
        std::vector<ClosedEnergyWatchdog> energy(R, ClosedEnergyWatchdog(m_base, m_params.energy_unit));
        SharedPacks packs(jobs);
        m_pours = 0;
        std::size_t next = 0;  // jobs before it are all taken
        int busy = 0;
        auto occupy = [&](int s, std::size_t k, double before) {
            taken[k] = true;
            job_of[s] = static_cast<int64_t>(k);
            wall_before[s] = before;
            started[s] = Clock::now();
            energy[s].reset();
            ++busy;
        };
        // a slot takes the first job it can start: its own pour, the pour of its shared pack,
        // or the opening of a settled pack (a job whose pack another slot pours waits)
        auto fill = [&](int s) {
            while (next < jobs.size() && taken[next]) ++next;
            for (std::size_t k = next; k < jobs.size(); ++k) {
                if (taken[k]) continue;
                const ReplicaJob& job = jobs[k];
                const SharedPacks::Need need = packs.need(job);
                if (need == SharedPacks::Need::Wait) continue;
                if (suspension && !suspension->admits(job.configuration)) return;  // draining
                if (need == SharedPacks::Need::Open) {
                    occupy(s, k, 0);
                    wall_before[s] = open(s, job, packs);
                    return;
                }
                if (need == SharedPacks::Need::Pour) packs.pouring(job);
                ++m_pours;
                start(s, job.pack_scene ? *job.pack_scene : *job.scene, job.replica);
                pouring_pack[s] = job.pack_scene != nullptr;
                occupy(s, k, 0);
                return;
            }
        };
        std::vector<cuda::SlotStatus> status;
        if (suspension && suspension->resume) {
            busy = resume(*suspension->resume, jobs, job_of, wall_before, taken);
            m_engine.read_status(status);
            for (int s = 0; s < R; ++s) {
                if (job_of[s] < 0) continue;
                const ReplicaJob& job = jobs[job_of[s]];
                pouring_pack[s] = job.pack_scene && status[s].stage.stage != Stage::Discharge;
                if (pouring_pack[s]) packs.pouring(job);
                else if (job.pack_scene) packs.release(job);  // opened before the suspension
            }
        }
        for (int s = 0; s < R; ++s)
            if (job_of[s] < 0) fill(s);
        // host reads about every 1000 steps, on the check grid
        const int64_t every = m_base.check_every;
        const int64_t between_reads = every * std::max<int64_t>(1, (1000 + every - 1) / every);
        while (busy > 0) {
            if (suspension && suspension->requested && suspension->requested()) {
                suspension->save(image(jobs, job_of, wall_before, started));
                return false;
            }
            m_engine.advance(between_reads, true);
            m_engine.read_status(status);
            for (int s = 0; s < R; ++s) {
                if (job_of[s] < 0) continue;
                const ReplicaJob& job = jobs[job_of[s]];
                watchdog(status[s], job, energy[s]);
                if (status[s].running) continue;
                const std::chrono::duration<double> wall = Clock::now() - started[s];
                if (pouring_pack[s]) {  // the pack settled: keep it, and open it for this job
                    ReplicaSnapshot pack{status[s].stage, {}};
                    m_engine.store_slot(s, pack.state.particles, pack.state.rows);
                    packs.settled(job, std::move(pack), wall_before[s] + wall.count());
                    pouring_pack[s] = false;
                    started[s] = Clock::now();
                    wall_before[s] = open(s, job, packs);
                    continue;
                }
                const ReplicaResult r = make_result(status[s].stage, job.scene->time_step,
                                                    job.scene->seed, job.replica,
                                                    status[s].last.in_funnel,
                                                    wall_before[s] + wall.count());
                job_of[s] = -1;
                --busy;
                on_result(job, r);
            }
            for (int s = 0; s < R; ++s)  // after the packs that settled: waiting jobs may start
                if (job_of[s] < 0) fill(s);
        }
        // drained with jobs left (a wall-time budget): nothing in flight to save
        return std::find(taken.begin(), taken.end(), false) == taken.end();
    }

    int64_t pours() const override { return m_pours; }

    void load_all(const SimState& state, bool baffle_closed) override {
        const int R = m_engine.slots();
        for (int s = 0; s < R; ++s)
            m_engine.load_slot(s, state.particles, state.rows, StepCounters{}, baffle_closed,
                               /*rebuild=*/s == R - 1);
    }

    void advance_all(int64_t steps) override {
        m_engine.advance(steps, false);
        m_engine.synchronize();
    }

private:
    /// Puts replica `replica` of `scene` into slot s: its funnel and stage rules, then its
    /// whole pour plan.
    void start(int s, const SceneDesc& scene, uint32_t replica) {
        configure(s, scene);
        m_engine.start_replica(s, Pourer(scene, replica).plan());
    }

    /// Slot s opens the settled pack of `job` for the job's own configuration: the state a
    /// fresh replica has at its opening. Returns the job's share of the pack's wall time.
    double open(int s, const ReplicaJob& job, SharedPacks& packs) {
        double share = 0;
        const ReplicaSnapshot pack = packs.take(job, share);
        configure(s, *job.scene);
        m_engine.continue_replica(s, pack.state, open_pack(pack.stage),
                                  Pourer(*job.scene, job.replica).plan().layers());
        m_engine.set_baffle(s, false);  // the baffle's contacts of this orifice go
        return share;
    }

    /// The funnel and stage rules of `scene` for slot s (a scene the pool can hold).
    void configure(int s, const SceneDesc& scene) {
        if (shared_params(scene) != m_shared)
            throw RunError(scene.path + ": a GPU replica pool holds scenes whose shared parameters "
                           "are equal (sim/pool_key.hpp: features, particles, material pairs and their "
                           "contact conventions, time step, grid extent, pour), and this one's are not "
                           "the base scene's (" + m_base.path + ")");
        const SimParams p = make_sim_params(scene);
        cuda::SlotConfig c;
        c.funnel = p.funnel;
        c.exit_z = p.exit_z;
        c.removal_z = p.removal_z;
        c.observe_radius = p.observe_radius;
        c.rules = make_stage_rules(scene, p);
        m_engine.set_config(s, c);
    }

    /// The replicas in flight: each slot's job and the whole engine.
    PoolImage image(const std::vector<ReplicaJob>& jobs, const std::vector<int64_t>& job_of,
                    const std::vector<double>& wall_before,
                    const std::vector<Clock::time_point>& started) {
        PoolImage out;
        out.pool = name();
        for (std::size_t s = 0; s < job_of.size(); ++s) {
            PoolImage::Slot slot;
            if (job_of[s] >= 0) {
                const ReplicaJob& job = jobs[job_of[s]];
                const std::chrono::duration<double> wall = Clock::now() - started[s];
                slot = {job.configuration, job.replica, wall_before[s] + wall.count()};
            }
            out.slots.push_back(slot);
        }
        m_engine.save_image(out.device);
        return out;
    }

    /// Loads a suspended pool's engine and gives each busy slot its job back; returns the
    /// busy slots.
    int resume(const PoolImage& in, const std::vector<ReplicaJob>& jobs,
               std::vector<int64_t>& job_of, std::vector<double>& wall_before,
               std::vector<bool>& taken) {
        if (in.pool != name() || static_cast<int>(in.slots.size()) != m_engine.slots())
            throw RunError("the saved replica pool (" + in.pool + ", " +
                           std::to_string(in.slots.size()) + " slots) is not of this kind and size");
        m_engine.load_image(in.device);
        int busy = 0;
        for (std::size_t s = 0; s < in.slots.size(); ++s) {
            const PoolImage::Slot& slot = in.slots[s];
            if (slot.configuration < 0) continue;
            const std::size_t k = job_index(jobs, slot);
            if (taken[k])
                throw RunError("the saved replica pool is damaged: replica " +
                               std::to_string(slot.replica) + " of configuration " +
                               std::to_string(slot.configuration) + " is in two slots");
            taken[k] = true;
            job_of[s] = static_cast<int64_t>(k);
            wall_before[s] = slot.wall_seconds;
            ++busy;
        }
        return busy;
    }

    /// The watchdogs of ReplicaRun, on a slot's latest totals (`energy`: the slot's
    /// closed-system energy rule, fed at each status read).
    void watchdog(const cuda::SlotStatus& st, const ReplicaJob& job, ClosedEnergyWatchdog& energy) const {
        const Observation& o = st.last;
        const std::string where = "replica " + std::to_string(job.replica) + " of " + job.scene->path +
                                  " went unstable by step " + std::to_string(st.stage.counters.step);
        const Breach breach = breached_limit(o, m_params.speed_limit);
        if (breach != Breach::kNone)
            throw UnstableRun(where + " (" + stage_name(st.stage.stage) + " stage): " +
                              breach_message(breach, o, m_params.speed_limit));
        const std::string grew = energy.look(st.stage, o.kinetic_energy, o.potential_energy, o.active);
        if (!grew.empty())
            throw UnstableRun(where + " (settle stage): " + grew + "; reduce time_step (see hopper info)");
    }

    const SceneDesc& m_base;
    int64_t m_pours = 0;
    SimParams m_params;
    SharedParams m_shared;  ///< what every slot shares: the base scene's
    cuda::DeviceEngine<FS> m_engine;
};

}  // namespace

std::unique_ptr<ReplicaPool> make_cuda_replica_pool(const SceneDesc& base, int slots) {
    return dispatch_features(derive_features(base), [&](auto fs) -> std::unique_ptr<ReplicaPool> {
        return std::make_unique<CudaReplicaPool<decltype(fs)>>(base, slots);
    });
}

}  // namespace hopper
