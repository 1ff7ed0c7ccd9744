#include "sim/pool_key.hpp"

#include "model/features.hpp"
#include "model/sim_params.hpp"

namespace hopper {

SharedParams shared_params(const SceneDesc& s) {
    const SimParams p = make_sim_params(s);
    SharedParams k;
    k.features = derive_features(s).describe();
    k.capacity = p.capacity;
    k.diameter = s.diameter;
    k.density = s.density;
    k.particle_particle = p.particle_particle;
    k.particle_wall = p.particle_wall;
    k.funnel_diameter = s.funnel_diameter;
    k.gravity = s.gravity;
    k.dt = p.dt;
    k.skin = p.skin;
    k.grid_bottom = p.grid_bottom;
    k.grid_top = p.grid_top;
    k.pour_mode = s.pour_mode;
    k.pour_height = s.pour_height;
    k.pour_speed = s.pour_speed;
    k.pour_speed_spread = s.pour_speed_spread;
    k.check_every = s.check_every;
    k.settle_kinetic_energy = s.settle_kinetic_energy;
    k.energy_unit = p.energy_unit;
    k.speed_limit = p.speed_limit;
    return k;
}

}  // namespace hopper
