#pragma once
#include <cstdint>
#include <string>

#include "core/vec3.hpp"

namespace hopper {

/// Stages of one replica, in order.
enum class Stage : int { Pour = 0, Settle = 1, Discharge = 2, Done = 3 };

/// Why a replica's run ended.
enum class EndReason : int {
    None = 0,
    Clogged = 1,      ///< an arch stopped the outflow: s is the avalanche size
    Emptied = 2,      ///< every particle left before a clog (censored)
    TimeLimit = 3,    ///< discharge time limit reached without a clog (censored)
    StagesDone = 4,   ///< the scene declared no discharge stage
};

const char* stage_name(Stage s);
const char* end_reason_name(EndReason r);

/// One row of the results table.
struct ReplicaResult {
    int32_t configuration = 0;     ///< index of the configuration in a study (0 for a run)
    uint64_t seed = 0;
    int64_t replica = 0;
    int64_t avalanche_size = -1;   ///< particles out between opening and the first clog
    Real clog_time = -1;           ///< time of the last exit before the clog, after opening [s]
    bool censored = false;         ///< no clog observed (emptied or time limit)
    EndReason reason = EndReason::None;
    Real pour_time = 0;            ///< simulated time of the pour stage [s]
    Real settle_time = 0;          ///< of the settle stage [s]
    Real discharge_time = 0;       ///< from opening to the end of the run [s]
    bool settled = false;          ///< the kinetic-energy criterion was met (not the time limit)
    int64_t particles_remaining = 0;
    int64_t steps = 0;
    Real wall_seconds = 0;
    int64_t rest_avalanche_size = -1;  ///< exits when the early clog rule first held (-1: never)
    Real rest_time = -1;               ///< that moment, after opening [s]
};

}  // namespace hopper
