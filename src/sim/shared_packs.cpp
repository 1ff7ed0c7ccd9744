#include "sim/shared_packs.hpp"

#include "core/error.hpp"

namespace hopper {

SharedPacks::SharedPacks(const std::vector<ReplicaJob>& jobs) {
    for (const ReplicaJob& j : jobs)
        if (j.pack_scene) ++m_packs[key(j)].users;
}

SharedPacks::Need SharedPacks::need(const ReplicaJob& job) const {
    if (!job.pack_scene) return Need::OwnPour;
    const Pack& p = m_packs.at(key(job));
    return p.ready ? Need::Open : p.pouring ? Need::Wait : Need::Pour;
}

void SharedPacks::pouring(const ReplicaJob& job) {
    Pack& p = m_packs.at(key(job));
    p.pouring = true;
}

void SharedPacks::settled(const ReplicaJob& job, ReplicaSnapshot pack, double wall_seconds) {
    Pack& p = m_packs.at(key(job));
    if (pack.stage.reason != EndReason::StagesDone || pack.stage.open_step >= 0)
        throw RunError("a shared pack of replica " + std::to_string(job.replica) +
                       " ended its pour and settling unexpectedly");
    p.pouring = false;
    p.ready = true;
    p.state = std::move(pack);
    p.wall_seconds = wall_seconds;
}

void SharedPacks::abandoned(const ReplicaJob& job) { m_packs.at(key(job)).pouring = false; }

void SharedPacks::release(const ReplicaJob& job) {
    const auto it = m_packs.find(key(job));
    if (it == m_packs.end()) return;
    if (--it->second.users <= it->second.taken) m_packs.erase(it);
}

ReplicaSnapshot SharedPacks::take(const ReplicaJob& job, double& wall_share) {
    const auto it = m_packs.find(key(job));
    if (it == m_packs.end() || !it->second.ready)
        throw RunError("replica " + std::to_string(job.replica) + " opened a pack that has not settled");
    Pack& p = it->second;
    wall_share = p.wall_seconds / p.users;
    ReplicaSnapshot out = ++p.taken < p.users ? p.state : std::move(p.state);
    if (p.taken >= p.users) m_packs.erase(it);
    return out;
}

}  // namespace hopper
