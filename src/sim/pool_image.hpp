#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sim/backend.hpp"
#include "sim/stage_machine.hpp"

namespace hopper {

/// Everything needed to continue one replica bit for bit (a checkpoint's content).
struct ReplicaSnapshot {
    StageState stage;
    SimState state;
};

/// A replica pool stopped with replicas in flight: which job each slot held, and the state
/// that continues them, so a suspended study loses no simulated time when it is resumed. The
/// CPU pool keeps its one replica as a snapshot; the GPU pool keeps its engine (its device
/// buffers, the contact rows compacted), which a pool of the same shape loads back exactly.
struct PoolImage {
    struct Slot {
        int64_t configuration = -1;  ///< of the slot's job; -1: the slot was idle
        int64_t replica = -1;
        double wall_seconds = 0;     ///< spent on it so far
    };
    std::string pool;                      ///< the pool's name(): "cpu" or "cuda"
    std::vector<Slot> slots;
    std::vector<ReplicaSnapshot> replicas;  ///< CPU: the busy slot's replica
    std::vector<std::pair<std::string, std::vector<uint8_t>>> device;  ///< GPU: named buffers
};

/// How a pool's run may be suspended and resumed (hopper study on SIGTERM).
struct Suspension {
    const PoolImage* resume = nullptr;     ///< replicas in flight from an earlier stop, or none
    std::function<bool()> requested;       ///< polled whenever the host looks at the replicas
    std::function<void(const PoolImage&)> save;  ///< receives the image once requested() is true
    /// Asked before a slot takes a job of this configuration; false: the slot stays empty and
    /// the pool drains (a wall-time budget that the job would outlast). Null: always.
    std::function<bool(int configuration)> admit;

    bool admits(int configuration) const { return !admit || admit(configuration); }
};

}  // namespace hopper
