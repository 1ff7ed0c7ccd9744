#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "sim/backend.hpp"
#include "sim/replica_run.hpp"

namespace hopper {

/// The progress report of a long run: one line updated in place on a terminal, plain lines
/// every `plain_interval` seconds otherwise (logs, CI). Shows the stage, simulated time,
/// steps per second, particles in the funnel and out, and an upper bound of the remaining
/// wall time (the remaining stage time limits at the current speed). finish() prints the
/// last state it was given, so the final line shows the run's end (the grains out at the clog).
class ProgressLine {
public:
    ProgressLine(const SceneDesc& scene, bool enabled, double plain_interval = 30);
    void update(const StageState& stage, const Observation& obs);
    void finish();

private:
    void print(const StageState& stage, const Observation& obs);

    StageState m_last_stage{};
    Observation m_last_obs{};
    bool m_seen = false;
    const SceneDesc& m_scene;
    bool m_enabled, m_tty;
    double m_interval;
    std::chrono::steady_clock::time_point m_start, m_last;
    int64_t m_start_step = -1;
};

}  // namespace hopper
