#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/replica_result.hpp"
#include "study/study.hpp"

namespace hopper {

/// What the rest of a study will cost, before it runs (`hopper study --plan`): per
/// configuration the replicas left (of this shard), the expected wall time of one replica on
/// this CPU at `threads` threads (sim/replica_cost.hpp: a start-up clog and a sustained flow;
/// where the results file holds rows of the configuration, the two weighed by the rows' mean
/// discharge time), the pour and settle shared by the configurations that open one pack, and the
/// total in core-hours, in GPU-hours on the cards of known rate, and replicas per hour here.
std::string describe_study_cost(const StudyDesc& study, const std::vector<ReplicaResult>& rows,
                                int64_t per_configuration, int threads);

}  // namespace hopper
