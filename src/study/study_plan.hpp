#pragma once
// Which replicas of a study a rank runs, and in which replica pools (app/study_command.cpp runs
// them): the configurations that share their settled packs, the pools of configurations with
// equal SharedParams, and the replicas not done yet dealt over shards and ranks.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sim/replica_pool.hpp"
#include "study/study.hpp"

namespace hopper {

struct StudyPlan {
    /// Per replica pool (named by its first configuration, so that a saved in-flight image is
    /// found again whatever is done already): the replicas this rank still has to run.
    std::map<std::string, std::vector<ReplicaJob>> pools;
    std::vector<std::string> pool_order;  ///< the pools in the order they run
    int pack_groups = 0;                  ///< groups of two or more configurations sharing packs
    std::size_t sharing_configurations = 0;
};

/// Replica-major order (replica 0 of every configuration, then replica 1, ...) keeps a partial
/// study balanced over its configurations; each replica belongs to rank (its index in that
/// order) mod ranks, whatever is done already, so a resumed rank gets back the replicas it had
/// in flight. With shared packs the replica index alone deals them, so that a pack's
/// configurations are on one rank. Shard k of K takes the replica indices r with r mod K = k.
StudyPlan plan_study(const StudyDesc& st, int shard, int shards, int rank, int ranks,
                     const std::function<bool(int configuration, int64_t replica)>& done);

}  // namespace hopper
