#include "study/study_plan.hpp"

#include <fmt/format.h>

#include <utility>

#include "sim/pool_key.hpp"

namespace hopper {

StudyPlan plan_study(const StudyDesc& st, int shard, int shards, int rank, int ranks,
                     const std::function<bool(int, int64_t)>& done) {
    StudyPlan plan;
    // configurations that share their settled packs (two or more with one pack key)
    std::map<std::string, std::vector<const StudyConfiguration*>> by_pack;
    for (const StudyConfiguration& c : st.configurations)
        if (!c.pack_key.empty()) by_pack[c.pack_key].push_back(&c);
    std::map<int, std::pair<const SceneDesc*, int>> pack_of;  // configuration -> (scene, group)
    for (const auto& [key, members] : by_pack) {
        if (members.size() < 2) continue;
        for (const StudyConfiguration* c : members) pack_of[c->index] = {&members.front()->pack_scene, plan.pack_groups};
        ++plan.pack_groups;
    }
    plan.sharing_configurations = pack_of.size();
    // a replica pool per set of configurations with equal SharedParams
    std::map<int, std::string> pool_of;
    for (const StudyConfiguration& c : st.configurations) {
        const SharedParams shared = shared_params(c.scene);
        for (const StudyConfiguration& first : st.configurations)
            if (shared_params(first.scene) == shared) {
                pool_of[c.index] = fmt::format("configuration {}", first.index);
                break;
            }
    }
    int64_t index = 0;
    for (int64_t r = 0; r < st.replicas; ++r) {
        if (r % shards != shard) continue;  // another shard's replica
        for (const StudyConfiguration& c : st.configurations) {
            const int64_t dealt = plan.pack_groups > 0 ? r / shards : index;
            ++index;
            if (dealt % ranks != rank) continue;
            if (done(c.index, r)) continue;
            const std::string& key = pool_of.at(c.index);
            if (!plan.pools.count(key)) plan.pool_order.push_back(key);
            ReplicaJob job{&c.scene, static_cast<uint32_t>(r), c.index};
            if (const auto it = pack_of.find(c.index); it != pack_of.end())
                std::tie(job.pack_scene, job.pack_group) = it->second;
            plan.pools[key].push_back(job);
        }
    }
    return plan;
}

}  // namespace hopper
