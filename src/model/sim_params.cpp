#include "model/sim_params.hpp"

#include <algorithm>
#include <cmath>

#include "scene/funnel_shape.hpp"
#include "scene/rough_floor.hpp"
#include "scene/timestep_analysis.hpp"

namespace hopper {

SimParams make_sim_params(const SceneDesc& s) {
    SimParams p;
    p.dt = s.time_step;
    p.gravity = {0, 0, -s.gravity};
    p.funnel = funnel_geometry(s);
    const MaterialDesc& a = s.particle;
    const MaterialDesc& w = s.wall;
    p.particle_particle = make_pair_material(a.young_modulus, a.poisson_ratio, a.young_modulus,
                                             a.poisson_ratio, a.restitution, a.friction,
                                             s.clamp_tensile, s.cap_spring_only);
    p.particle_wall = make_pair_material(a.young_modulus, a.poisson_ratio, w.young_modulus,
                                         w.poisson_ratio, w.restitution, w.friction,
                                         s.clamp_tensile, s.cap_spring_only);
    p.skin = s.neighbor_skin;
    p.max_radius = s.max_radius();
    p.exit_z = -s.exit_depth;
    p.removal_z = -s.removal_depth;
    p.observe_radius = s.clog_region * s.orifice_diameter;
    // a millionth of the settle threshold (or of the default one when it is 0): sums of
    // thousands of particles at metres per second stay far below int64 overflow
    const Real reference = std::max(s.settle_kinetic_energy, 0.5 * s.particle_mass() * 1e-6);
    p.energy_unit = reference * 1e-6;
    // nothing in a funnel moves ten times faster than the fastest expected impact (or than
    // the free-fall speed over a diameter, for scenes that start at rest)
    p.speed_limit = 10 * std::max(expected_impact_speed(s), std::sqrt(s.gravity * s.diameter));
    p.capacity = s.count + static_cast<int64_t>(rough_floor_sites(s).size());  // floor first
    p.grid_bottom = p.removal_z - s.diameter;
    p.grid_top = s.pour_height + 2 * s.diameter;
    for (std::size_t k = 0; k < s.given.size(); ++k) {
        const Real z = s.given[k].position.z, d = std::max(s.diameter, 2 * s.given_radius(k));
        p.grid_bottom = std::min(p.grid_bottom, z - d);
        p.grid_top = std::max(p.grid_top, z + 2 * d);
    }
    return p;
}

}  // namespace hopper
