#include "sim/run_limits.hpp"

#include <fmt/format.h>

namespace hopper {

Breach breached_limit(const Observation& totals, Real speed_limit) {
    if (totals.max_overlap > kMaxOverlapRatio) return Breach::kOverlap;
    if (totals.nonfinite != 0 || totals.escaped != 0 || totals.max_speed > speed_limit)
        return Breach::kRunaway;
    return Breach::kNone;
}

std::string breach_message(Breach breach, const Observation& totals, Real speed_limit) {
    switch (breach) {
        case Breach::kOverlap:
            return fmt::format("a contact overlaps by {:.3g} of a particle radius, beyond the limit "
                               "{:g}; the material is too soft for its load or the time step too "
                               "large (see hopper info)",
                               totals.max_overlap, kMaxOverlapRatio);
        case Breach::kRunaway:
            return fmt::format("{} particle(s) with NaN or infinite values, {} outside the funnel "
                               "wall, fastest {:.4g} m/s against the limit {:.4g} m/s (10x the "
                               "expected impact speed or the free-fall speed over a diameter); "
                               "reduce time_step (see hopper info)",
                               totals.nonfinite, totals.escaped, totals.max_speed, speed_limit);
        case Breach::kNone: break;
    }
    return {};
}

}  // namespace hopper
