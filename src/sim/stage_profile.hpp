#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/backend.hpp"
#include "sim/replica_result.hpp"

namespace hopper {

/// Where one stage of a replica's wall time went (ReplicaRun::profile; printed by hopper run
/// and hopper bench --replica).
struct StageProfile {
    Stage stage = Stage::Pour;
    bool clog_window = false;  ///< the discharge's end: from the last exit to the clog verdict
    double wall = 0;          ///< seconds in the stage: steps, stage checks, insertions
    double rebuild_wall = 0;  ///< of which neighbour-row rebuilds (a backend that times them)
    double check_wall = 0;    ///< of which stage checks (observation, watchdogs, decisions)
    double insert_wall = 0;   ///< of which layer insertions (the pour)
    int64_t steps = 0, rebuilds = 0, insertions = 0;
    int64_t grains = 0;       ///< in the simulation at the stage's end
    double partners_per_grain = 0;  ///< listed neighbours (within the skin), at the stage's end
    double contacts_per_grain = 0;  ///< of them touching
};

/// The listed and touching neighbours per grain of a state (at a stage's end).
void count_neighbours(const SimState& state, StageProfile& profile);

/// Builds the profile of a run from its check intervals: each interval's steps, rebuilds and
/// wall time go to its stage; during the discharge, the intervals after the last exit are kept
/// apart and, when the run ends clogged, become the clog window's row.
class StageProfiler {
public:
    /// Before a check interval of `stage`; `rebuild_seconds` as the backend reports them,
    /// `insert_seconds` the layer insertions' so far.
    void begin(Stage stage, const StepCounters& c, double rebuild_seconds, double insert_seconds);
    /// After it: its whole wall time, and the stage check's (insertions included).
    void end(const StepCounters& c, double rebuild_seconds, double insert_seconds, double wall, double check_wall);
    /// The stage ended with this state: its neighbours.
    void stage_ended(const SimState& state);
    /// The run ended: the clog window splits from the discharge where it clogged.
    void finish(EndReason reason);
    const std::vector<StageProfile>& stages() const { return m_stages; }

private:
    std::vector<StageProfile> m_stages;
    StageProfile m_quiet{.stage = Stage::Discharge, .clog_window = true};  ///< since the last exit
    Stage m_stage = Stage::Pour;
    int64_t m_steps0 = 0, m_rebuilds0 = 0, m_last_exit0 = 0;
    double m_rebuild0 = 0, m_insert0 = 0;
};

/// A table of the stages: wall time and share, steps and time per step, rebuilds (how often,
/// their share of the time), stage checks and insertions, grains and their neighbours.
std::string describe_stage_profile(const std::vector<StageProfile>& stages);

}  // namespace hopper
