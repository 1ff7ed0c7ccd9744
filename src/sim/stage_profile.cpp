#include "sim/stage_profile.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/vec3.hpp"

namespace hopper {

void count_neighbours(const SimState& state, StageProfile& out) {
    const ParticleStore& p = state.particles;
    const ContactRows& rows = state.rows;
    int64_t grains = 0, listed = 0, touching = 0;
    for (std::size_t i = 0; i < p.size() && i < rows.rows(); ++i) {
        if (!p.active[i]) continue;
        ++grains;
        for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k) {
            const int32_t j = rows.partner[k];
            if (j < 0) continue;
            ++listed;
            touching += norm(p.position[i] - p.position[j]) < p.radius[i] + p.radius[j];
        }
    }
    out.grains = grains;
    out.partners_per_grain = grains ? static_cast<double>(listed) / grains : 0;
    out.contacts_per_grain = grains ? static_cast<double>(touching) / grains : 0;
}

namespace {

void add(StageProfile& to, const StageProfile& d) {
    to.wall += d.wall;
    to.rebuild_wall += d.rebuild_wall;
    to.check_wall += d.check_wall;
    to.insert_wall += d.insert_wall;
    to.steps += d.steps;
    to.rebuilds += d.rebuilds;
    to.insertions += d.insertions;
}

}  // namespace

void StageProfiler::begin(Stage stage, const StepCounters& c, double rebuild_seconds, double insert_seconds) {
    if (m_stages.empty() || m_stages.back().stage != stage) m_stages.push_back({.stage = stage});
    m_stage = stage;
    m_steps0 = c.step;
    m_rebuilds0 = c.rebuilds;
    m_last_exit0 = c.last_exit_step;
    m_rebuild0 = rebuild_seconds;
    m_insert0 = insert_seconds;
}

void StageProfiler::end(const StepCounters& c, double rebuild_seconds, double insert_seconds, double wall,
                        double check_wall) {
    StageProfile d;
    d.wall = wall;
    d.insert_wall = insert_seconds - m_insert0;
    d.check_wall = check_wall - d.insert_wall;
    d.insertions = insert_seconds > m_insert0;
    d.rebuild_wall = std::max(rebuild_seconds - m_rebuild0, 0.0);
    d.steps = c.step - m_steps0;
    d.rebuilds = c.rebuilds - m_rebuilds0;
    if (m_stage != Stage::Discharge) {
        add(m_stages.back(), d);
    } else if (c.last_exit_step > m_last_exit0) {  // an exit: the quiet time before it was flow
        add(m_stages.back(), m_quiet);
        add(m_stages.back(), d);
        m_quiet = {.stage = Stage::Discharge, .clog_window = true};
    } else {
        add(m_quiet, d);
    }
}

void StageProfiler::stage_ended(const SimState& state) {
    count_neighbours(state, m_stages.back());
    if (m_stage == Stage::Discharge) count_neighbours(state, m_quiet);
}

void StageProfiler::finish(EndReason reason) {
    if (m_quiet.steps == 0) return;
    if (reason == EndReason::Clogged) m_stages.push_back(m_quiet);
    else add(m_stages.back(), m_quiet);
    m_quiet = {.stage = Stage::Discharge, .clog_window = true};
}

std::string describe_stage_profile(const std::vector<StageProfile>& stages) {
    double total = 0;
    int64_t steps = 0, rebuilds = 0;
    for (const StageProfile& s : stages) {
        total += s.wall;
        steps += s.steps;
        rebuilds += s.rebuilds;
    }
    std::string out =
        "| stage | wall | share | steps | us/step | rebuilds | steps per rebuild | rebuilds' share | "
        "checks' share | insertions (share) | grains | listed / touching per grain |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    auto share = [](double part, double whole) { return whole > 0 ? fmt::format("{:.0f} %", 100 * part / whole) : std::string("-"); };
    for (const StageProfile& s : stages) {
        out += fmt::format("| {} | {:.2f} s | {} | {} | {:.0f} | {} | {} | {} | {} | {} | {} | {:.1f} / {:.1f} |\n",
                           s.clog_window ? "clog window" : stage_name(s.stage), s.wall, share(s.wall, total), s.steps,
                           s.steps ? 1e6 * s.wall / s.steps : 0.0, s.rebuilds,
                           s.rebuilds ? fmt::format("{:.1f}", static_cast<double>(s.steps) / s.rebuilds) : "-",
                           share(s.rebuild_wall, s.wall), share(s.check_wall, s.wall),
                           s.insertions ? fmt::format("{} ({})", s.insertions, share(s.insert_wall, s.wall)) : "-",
                           s.grains, s.partners_per_grain, s.contacts_per_grain);
    }
    double rebuild_wall = 0;
    for (const StageProfile& s : stages) rebuild_wall += s.rebuild_wall;
    out += fmt::format("| all | {:.2f} s | 100 % | {} | {:.0f} | {} | {} | {} | | | | |\n", total, steps,
                       steps ? 1e6 * total / steps : 0.0, rebuilds,
                       rebuilds ? fmt::format("{:.1f}", static_cast<double>(steps) / rebuilds) : "-",
                       share(rebuild_wall, total));
    return out;
}

}  // namespace hopper
