#pragma once
#include <map>
#include <vector>

#include "sim/replica_result.hpp"

namespace hopper {

/// A wall-clock budget for one run of a study (a batch job's time limit):
/// a slot takes a new replica only while that replica is expected to end within the budget,
/// so the pool drains instead of leaving replicas half done, and the run suspends once the
/// budget is spent. Times are seconds since the run started (passed in, so it is clock-free).
class WallTimeBudget {
public:
    /// `seconds` <= 0: no budget. `known`: rows of earlier runs (their wall times are the
    /// estimate until this run has rows of its own).
    WallTimeBudget(double seconds, const std::vector<ReplicaResult>& known);

    /// A row this run produced.
    void finished(const ReplicaResult& row);
    bool limited() const { return m_seconds > 0; }
    bool spent(double elapsed) const { return limited() && elapsed >= m_seconds; }
    /// Whether a replica of this configuration started now is expected to end in time.
    bool admits(int configuration, double elapsed) const;
    /// The expected wall time of a replica of the configuration: the mean of its rows of this
    /// run, else of its earlier rows, else of all rows of this run, else of all earlier rows;
    /// 0 when there are none.
    double expected_seconds(int configuration) const;

private:
    struct Mean {
        double sum = 0;
        long count = 0;
        void add(double v) { sum += v, ++count; }
    };
    double m_seconds;
    std::map<int, Mean> m_now, m_before;  ///< per configuration
    Mean m_now_all, m_before_all;
};

}  // namespace hopper
