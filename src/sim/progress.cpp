#include "sim/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace hopper {

ProgressLine::ProgressLine(const SceneDesc& scene, bool enabled, double plain_interval)
    : m_scene(scene), m_enabled(enabled), m_tty(isatty(fileno(stderr)) != 0),
      m_interval(m_tty ? 0.5 : plain_interval), m_start(std::chrono::steady_clock::now()),
      m_last(m_start) {}

void ProgressLine::update(const StageState& s, const Observation& obs) {
    if (!m_enabled) return;
    const auto now = std::chrono::steady_clock::now();
    if (m_start_step < 0) m_start_step = s.counters.step;
    m_last_stage = s;
    m_last_obs = obs;
    m_seen = true;
    if (std::chrono::duration<double>(now - m_last).count() < m_interval) return;
    print(s, obs);
}

void ProgressLine::print(const StageState& s, const Observation& obs) {
    const auto now = std::chrono::steady_clock::now();
    m_last = now;
    const double wall = std::chrono::duration<double>(now - m_start).count();
    const double rate = (s.counters.step - m_start_step) / std::max(wall, 1e-9);
    const double dt = m_scene.time_step, t = s.counters.step * dt;
    // simulated time left at most: the limits of the stages still ahead
    double left = 0;
    if ((s.stage == Stage::Settle || s.stage == Stage::Pour) && m_scene.settle_open_at > 0)
        left += std::max(m_scene.settle_open_at - t, 0.0);
    else if (s.stage == Stage::Settle || s.stage == Stage::Pour)
        left += m_scene.settle_max_time - (s.pour_end_step >= 0 ? t - s.pour_end_step * dt : 0);
    if (m_scene.run_discharge && s.stage != Stage::Done)
        left += m_scene.discharge_time_limit - (s.open_step >= 0 ? t - s.open_step * dt : 0);
    const double eta = std::max(left, 0.0) / dt / std::max(rate, 1e-9);
    const std::string line = fmt::format(
        "{:<9} t = {:.4f} s  {:.0f} steps/s  in funnel {}  out {}  ETA <= {:.0f} s",
        stage_name(s.stage), t, rate, obs.in_funnel, s.counters.exits - s.exits_at_open, eta);
    if (m_tty) std::fprintf(stderr, "\r\033[K%s", line.c_str());
    else std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
}

void ProgressLine::finish() {
    if (!m_enabled || !m_seen) return;
    print(m_last_stage, m_last_obs);  // the end, whenever the last line was printed
    if (m_tty) std::fprintf(stderr, "\n");
    m_seen = false;
}

}  // namespace hopper
