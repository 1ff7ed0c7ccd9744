#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "scene/scene.hpp"
#include "sim/backend.hpp"
#include "sim/pool_image.hpp"
#include "sim/replica_result.hpp"

namespace hopper {

/// One replica to run: a scene (a configuration of a sweep) and the replica index, which with
/// the scene's seed keys every random number of the replica.
struct ReplicaJob {
    const SceneDesc* scene = nullptr;
    uint32_t replica = 0;
    int configuration = 0;  ///< the job's configuration in a study (names it in a PoolImage)
    /// A shared pack (sim/shared_packs.hpp): the scene that pours and settles the pack of the
    /// job's group (the job's scene without its discharge), or null for a replica's own pour.
    const SceneDesc* pack_scene = nullptr;
    int pack_group = -1;
};

/// The index in `jobs` of the job a saved slot of a PoolImage held; RunError when it is not
/// among them (the image is of another run).
inline std::size_t job_index(const std::vector<ReplicaJob>& jobs, const PoolImage::Slot& slot) {
    for (std::size_t k = 0; k < jobs.size(); ++k)
        if (jobs[k].configuration == slot.configuration && jobs[k].replica == slot.replica) return k;
    throw RunError("the saved replica " + std::to_string(slot.replica) + " of configuration " +
                   std::to_string(slot.configuration) + " is not among the replicas left to run");
}

/// Runs many replicas, each through its own stage machine to its own end (docs/architecture.md "Backend
/// and replica pool interfaces"). A replica's result depends only on its scene, seed and index, never on which slot
/// or batch ran it.
class ReplicaPool {
public:
    using ResultFn = std::function<void(const ReplicaJob&, const ReplicaResult&)>;

    virtual ~ReplicaPool() = default;
    virtual std::string name() const = 0;
    /// Replicas advanced at the same time.
    virtual int slots() const = 0;
    /// Runs every job; `on_result` is called as each one ends (in the order they end). With a
    /// `suspension`, the replicas in flight of its image are continued first (they must be
    /// among `jobs`), and once it is requested the pool hands the image of the replicas then
    /// in flight to suspension->save and returns false; true when every job has ended.
    virtual bool run(const std::vector<ReplicaJob>& jobs, const ResultFn& on_result,
                     const Suspension* suspension = nullptr) = 0;

    /// For benchmarks: every slot gets a copy of `state`, and advance_all steps them all
    /// (no stage machine) and returns once the steps are done.
    virtual void load_all(const SimState& state, bool baffle_closed) = 0;
    virtual void advance_all(int64_t steps) = 0;

    /// Pours the last run() did: one per replica, or one per shared pack.
    virtual int64_t pours() const = 0;
};

}  // namespace hopper
