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

/// A table of the stages: wall time and share, steps and time per step, rebuilds (how often,
/// their share of the time), stage checks and insertions, grains and their neighbours.
std::string describe_stage_profile(const std::vector<StageProfile>& stages);

}  // namespace hopper
