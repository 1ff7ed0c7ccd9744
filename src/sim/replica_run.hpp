#pragma once
#include <functional>
#include <memory>

#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "scene/scene.hpp"
#include "sim/backend.hpp"
#include "sim/stage_profile.hpp"
#include "sim/closed_energy_watchdog.hpp"
#include "sim/comm.hpp"
#include "sim/pool_image.hpp"
#include "sim/pour.hpp"
#include "sim/replica_result.hpp"
#include "sim/stage_machine.hpp"

namespace hopper {

/// Hooks for output; the stage machine itself does no I/O.
struct RunHooks {
    /// Called at each check (every check_every steps) after the stage update.
    std::function<void(const StageState&, const Observation&)> on_check;
    /// Called when a snapshot is due (every snapshot_every steps).
    std::function<void(const StageState&, const Backend&)> on_snapshot;
    /// Asked at each check whether to write a checkpoint now.
    std::function<void(const StageState&, const Backend&)> on_checkpoint;
    /// Asked at each check, last: returning true stops run() early (stage() is then not Done
    /// and the returned row is no result; the caller has saved what it needs to continue).
    std::function<bool(const StageState&, const Backend&)> suspend;
};

/// One replica of a scene from pour to clog (docs/model.md §7): pour
/// (with the baffle closed), settle until the kinetic energy per particle falls below the
/// threshold (or the settle time limit), open the baffle, discharge until the first clog, the
/// funnel empties, or the time limit. Decisions are taken every check_every steps from
/// integer counts and order-independent reductions, so they never depend on threads or ranks.
class ReplicaRun {
public:
    ReplicaRun(const SceneDesc& scene, std::unique_ptr<Backend> backend, uint32_t replica = 0,
               const Comm& comm = serial_comm());

    /// Continues from a checkpoint instead of the beginning.
    void restore(const StageState& stage, const SimState& state);
    /// Continues from a shared pack (sim/shared_packs.hpp), the state at the end of the
    /// settling of the pack scene: opens the baffle as a fresh replica of this scene would.
    void open_settled(const ReplicaSnapshot& pack);

    /// Runs to the end; returns the result row.
    ReplicaResult run(const RunHooks& hooks = {});

    const StageState& stage() const { return m_stage; }
    /// Where the wall time of run() went, stage by stage (the stages it ran through).
    const std::vector<StageProfile>& profile() const { return m_profiler.stages(); }
    const Backend& backend() const { return *m_backend; }
    /// For measurements after the run (the stage machine no longer drives it).
    Backend& backend() { return *m_backend; }
    Real time() const { return m_stage.counters.step * m_scene.time_step; }

    static const Comm& serial_comm();

private:
    void check(Observation& obs);
    void watchdog(const Observation& obs) const;
    [[noreturn]] void overlap_watchdog(const Observation& totals) const;
    void closed_system_watchdog(int64_t kinetic, int64_t potential, int64_t active);
    void insert_next_layer();

    const SceneDesc& m_scene;
    std::unique_ptr<Backend> m_backend;
    uint32_t m_replica;
    const Comm& m_comm;
    PourPlan m_plan;
    int64_t m_layers_in = 0;  ///< pour batches inserted
    StageState m_stage;
    SimParams m_params;  ///< the scene's derived limits and units (energy unit, speed limit)
    StageRules m_rules;
    Observation m_last{};
    ClosedEnergyWatchdog m_energy_watchdog;
    StageProfiler m_profiler;
    double m_insert_seconds = 0;  ///< layer insertions so far (the profile's)
};

/// The stage rules of a scene (shared by every backend's stage machine).
StageRules make_stage_rules(const SceneDesc& scene, const SimParams& params);

/// The result row of a replica whose stage machine ended in `s`; `in_funnel` is the last
/// observed count of particles still in the funnel.
ReplicaResult make_result(const StageState& s, Real dt, uint64_t seed, int64_t replica,
                          int64_t in_funnel, Real wall_seconds);

}  // namespace hopper
