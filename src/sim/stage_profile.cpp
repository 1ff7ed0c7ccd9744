#include "sim/stage_profile.hpp"

#include <fmt/format.h>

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
                           stage_name(s.stage), s.wall, share(s.wall, total), s.steps,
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
