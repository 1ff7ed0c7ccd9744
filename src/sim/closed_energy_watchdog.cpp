#include "sim/closed_energy_watchdog.hpp"

#include <fmt/format.h>

#include "sim/observation.hpp"

namespace hopper {

std::string ClosedEnergyWatchdog::look(const StageState& stage, int64_t kinetic, int64_t potential,
                                       int64_t active) {
    // The look at the check that ended the pour (the GPU pool reads the stage after that
    // check's update) is from before the last layer entered: not yet the closed pile.
    if (stage.stage != Stage::Settle || stage.pour_end_step == stage.counters.step) {
        m_valid = false;
        return {};
    }
    const Real ke = kinetic * m_energy_unit;
    const Real energy = ke + potential * m_energy_unit * kPotentialUnits;
    const Real slack = m_kinetic + active * m_slack_per_particle;
    std::string grew;
    if (m_valid && energy > m_energy + slack)
        grew = fmt::format("the energy of the closed pile grew from {:.6g} J to {:.6g} J within {} "
                           "steps (more than the {:.3g} J the contacts could give back)",
                           m_energy, energy, stage.counters.step - m_step, slack);
    m_energy = energy;
    m_kinetic = ke;
    m_step = stage.counters.step;
    m_valid = true;
    return grew;
}

}  // namespace hopper
