#pragma once
#include <cstdint>
#include <string>

#include "core/vec3.hpp"
#include "scene/scene.hpp"
#include "sim/stage_machine.hpp"

namespace hopper {

/// While a pile settles nothing enters or leaves and the baffle is closed: kinetic plus
/// potential energy can only fall, except for elastic energy the contacts give back, which is
/// at most the kinetic energy they took in. A rise beyond the previous look's kinetic energy
/// plus a tenth of m g d per particle is energy from nowhere. Fed with a replica's totals at
/// each look (every check on the host, every status read in the GPU pool); outside the settle
/// stage it forgets.
class ClosedEnergyWatchdog {
public:
    ClosedEnergyWatchdog(const SceneDesc& scene, Real energy_unit)
        : m_energy_unit(energy_unit),
          m_slack_per_particle(0.1 * scene.particle_mass() * scene.gravity * scene.diameter) {}

    /// Empty while the energy behaves; otherwise what grew, from what to what, and within how
    /// many steps since the previous look (for UnstableRun).
    std::string look(const StageState& stage, int64_t kinetic, int64_t potential, int64_t active);
    void reset() { m_valid = false; }

private:
    Real m_energy_unit, m_slack_per_particle;
    bool m_valid = false;
    Real m_energy = 0, m_kinetic = 0;
    int64_t m_step = 0;
};

}  // namespace hopper
