#pragma once
#include <functional>
#include <memory>

#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "scene/scene.hpp"
#include "sim/backend.hpp"
#include "sim/comm.hpp"
#include "sim/pour.hpp"
#include "sim/replica_result.hpp"

namespace hopper {

/// The stage machine's own state: with the SimState it is all a checkpoint needs.
struct StageState {
    Stage stage = Stage::Pour;
    StepCounters counters;
    int64_t inserted = 0;          ///< particles poured so far
    int64_t pour_end_step = -1;
    int64_t open_step = -1;
    int64_t exits_at_open = 0;
    bool baffle_closed = true;
    bool settled = false;
    EndReason reason = EndReason::None;
};

/// Hooks for output; the stage machine itself does no I/O.
struct RunHooks {
    /// Called at each check (every check_every steps) after the stage update.
    std::function<void(const StageState&, const Observation&)> on_check;
    /// Called when a snapshot is due (every snapshot_every steps).
    std::function<void(const StageState&, const Backend&)> on_snapshot;
    /// Asked at each check whether to write a checkpoint now.
    std::function<void(const StageState&, const Backend&)> on_checkpoint;
};

/// One replica of a scene from pour to clog (study.md "Procedure of one replica"): pour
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

    /// Runs to the end; returns the result row.
    ReplicaResult run(const RunHooks& hooks = {});

    const StageState& stage() const { return m_stage; }
    const Backend& backend() const { return *m_backend; }
    Real time() const { return m_stage.counters.step * m_scene.time_step; }

    static const Comm& serial_comm();

private:
    void check(Observation& obs);
    void watchdog(const Observation& obs) const;
    void insert_particles(Real highest);
    void open_baffle();
    void finish(EndReason reason);
    ReplicaResult result(Real wall_seconds) const;

    const SceneDesc& m_scene;
    std::unique_ptr<Backend> m_backend;
    uint32_t m_replica;
    const Comm& m_comm;
    Pourer m_pourer;
    StageState m_stage;
    SimParams m_params;  ///< the scene's derived limits and units (energy unit, speed limit)
    Observation m_last{};
};

}  // namespace hopper
