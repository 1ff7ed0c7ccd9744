#include "sim/pool_key.hpp"

#include <fmt/format.h>

#include "model/features.hpp"
#include "model/sim_params.hpp"

namespace hopper {

std::string pool_key(const SceneDesc& s) {
    auto mat = [](const MaterialDesc& m) {
        return fmt::format("{}/{}/{}/{}", m.young_modulus, m.poisson_ratio, m.friction, m.restitution);
    };
    const SimParams p = make_sim_params(s);
    return fmt::format("{}|N{}|d{}|rho{}|{}|{}|{}|D0{}|g{}|dt{}|skin{}|z{}..{}|pour{}/{}/{}/{}|"
                       "check{}|settle{}",
                       derive_features(s).describe(), p.capacity, s.diameter, s.density,
                       mat(s.particle), mat(s.wall), s.clamp_tensile, s.funnel_diameter, s.gravity,
                       s.time_step, s.neighbor_skin, p.grid_bottom, p.grid_top,
                       static_cast<int>(s.pour_mode), s.pour_height, s.pour_speed,
                       s.pour_speed_spread, s.check_every, s.settle_kinetic_energy);
}

}  // namespace hopper
