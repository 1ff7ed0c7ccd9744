#include "study/wall_time_budget.hpp"

namespace hopper {

WallTimeBudget::WallTimeBudget(double seconds, const std::vector<ReplicaResult>& known)
    : m_seconds(seconds) {
    for (const ReplicaResult& r : known) {
        m_before[r.configuration].add(r.wall_seconds);
        m_before_all.add(r.wall_seconds);
    }
}

void WallTimeBudget::finished(const ReplicaResult& row) {
    m_now[row.configuration].add(row.wall_seconds);
    m_now_all.add(row.wall_seconds);
}

double WallTimeBudget::expected_seconds(int configuration) const {
    for (const std::map<int, Mean>* per : {&m_now, &m_before}) {
        const auto it = per->find(configuration);
        if (it != per->end() && it->second.count > 0) return it->second.sum / it->second.count;
    }
    for (const Mean* all : {&m_now_all, &m_before_all})
        if (all->count > 0) return all->sum / all->count;
    return 0;
}

bool WallTimeBudget::admits(int configuration, double elapsed) const {
    return !limited() || elapsed + expected_seconds(configuration) < m_seconds;
}

}  // namespace hopper
