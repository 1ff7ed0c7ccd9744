#pragma once
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "sim/pool_image.hpp"
#include "sim/replica_pool.hpp"

namespace hopper {

/// The settled packs of an orifice sweep on a flat bottom (docs/model.md §8). With the baffle
/// closed the bottom is one plane whatever the orifice, so the pour and the settling do not
/// depend on D: the configurations of one pack group pour and settle replica r once (the
/// group's pack scene, which has no discharge stage) and each opens that same pack. Opening it
/// for a configuration gives that configuration's fresh replica bit for bit. A pool asks here
/// what a job needs, and keeps each pack until every job of its group for that replica took it.
class SharedPacks {
public:
    enum class Need {
        OwnPour,  ///< the job pours its own replica (no pack group)
        Pour,     ///< nobody pours the pack yet: this slot pours it
        Wait,     ///< another slot is pouring it
        Open,     ///< it is settled: open it
    };

    /// Counts, for every (pack group, replica) among `jobs`, how many jobs will open it.
    explicit SharedPacks(const std::vector<ReplicaJob>& jobs);

    Need need(const ReplicaJob& job) const;
    /// A slot starts pouring the job's pack.
    void pouring(const ReplicaJob& job);
    /// The job's pack has settled: its state at the end of the settling and the wall time it took.
    void settled(const ReplicaJob& job, ReplicaSnapshot pack, double wall_seconds);
    /// A slot that poured a pack stopped before it settled (a suspended pool).
    void abandoned(const ReplicaJob& job);
    /// The job takes the settled pack: the state that opens it (open_pack) and the job's share
    /// of the pour's wall time; the pack is freed after its last user.
    ReplicaSnapshot take(const ReplicaJob& job, double& wall_share);
    /// A job of the pack's group that will not open it (resumed past its opening).
    void release(const ReplicaJob& job);

private:
    using Key = std::pair<int, uint32_t>;  ///< (pack group, replica)
    struct Pack {
        int users = 0;      ///< jobs that will open it
        int taken = 0;
        bool pouring = false;
        bool ready = false;
        ReplicaSnapshot state;
        double wall_seconds = 0;
    };
    static Key key(const ReplicaJob& job) { return {job.pack_group, job.replica}; }
    std::map<Key, Pack> m_packs;
};

}  // namespace hopper
