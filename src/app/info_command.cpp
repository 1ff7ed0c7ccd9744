#include <fmt/format.h>

#include <cmath>

#include "app/commands.hpp"
#include "model/features.hpp"
#include "model/memory_estimate.hpp"
#include "model/precision_check.hpp"
#include "scene/funnel_shape.hpp"
#include "scene/rough_floor.hpp"
#include "scene/timestep_analysis.hpp"
#include "sim/replica_cost.hpp"

namespace hopper {

int info_command(const std::string& path, int threads) {
    const SceneDesc s = load_scene(path);
    const Features f = derive_features(s);
    const FunnelShape shape = funnel_shape(s);
    fmt::print("scene {}\n", s.path);
    fmt::print("  particles   {} of d = {:.4g} m, rho = {:g} kg/m^3, m = {:.4e} kg\n", s.count,
               s.diameter, s.density, s.particle_mass());
    fmt::print("  funnel      D0 = {:.4g} m ({:.2f} d), D = {:.4g} m ({:.2f} d), theta = {:g} deg, "
               "cone height {:.4g} m\n",
               s.funnel_diameter, s.funnel_diameter / s.diameter, s.orifice_diameter,
               s.orifice_diameter / s.diameter, s.cone_angle_deg, shape.cone_top_z);
    if (const std::size_t glued = rough_floor_sites(s).size(); glued > 0)
        fmt::print("  floor       rough: {} glued spheres of d on the bottom (ids 0 to {}), infinite mass\n",
                   glued, glued - 1);
    if (s.cylinder_wall_speed != 0)
        fmt::print("  wall motion the cylinder's surface slides {} at {:.4g} m/s\n",
                   s.cylinder_wall_speed > 0 ? "up" : "down", std::abs(s.cylinder_wall_speed));
    fmt::print("  features    {}\n", f.describe());
    fmt::print("  neighbours  skin {:.3g} d: rows rebuilt once a grain has moved {:.3g} d\n",
               s.neighbor_skin / s.diameter, s.neighbor_skin / s.diameter / 2);
    if (f.friction)
        fmt::print("  contact     Coulomb cap mu max(F_n, 0) on {} (docs/model.md §4{}); tensile normal "
                   "force {}\n",
                   s.cap_spring_only ? "the spring only, no dashpot while sliding" : "the total tangential force",
                   s.cap_spring_only ? "(a)" : "(b)", s.clamp_tensile ? "clamped to 0" : "allowed");
    if (s.time_step_rayleigh > 0)
        fmt::print("  time step   given as {:g} t_R of the material as written = {:.4e} s\n",
                   s.time_step_rayleigh, s.time_step_given);
    if (s.young_modulus_scale != 1)
        fmt::print("  softening   young_modulus_scale {:g}: E = {:.4g} Pa (walls {:.4g} Pa); the time "
                   "step {:.4e} s is scaled by {:g}^(-2/5) = {:.4f} to {:.4e} s (docs/model.md §6: t_c "
                   "goes as E^(-2/5))\n",
                   s.young_modulus_scale, s.particle.young_modulus, s.wall.young_modulus,
                   s.time_step_given, s.young_modulus_scale, std::pow(s.young_modulus_scale, -0.4),
                   s.time_step);
    fmt::print("{}", describe_timestep(s, analyse_timestep(s)));
    fmt::print("{}", describe_precision(analyse_precision(s)));
    if (!s.pour_file.empty())
        fmt::print("initial state {} particles from {}{}\n", s.count, s.pour_file,
                   s.initial_overlaps.empty() ? ", none overlapping" : ": " + s.initial_overlaps);
    else if (!s.initial_overlaps.empty())
        fmt::print("initial state {}\n", s.initial_overlaps);
    const MemoryEstimate m = estimate_memory(s, f);
    fmt::print("memory estimate (CPU backend)\n"
               "  particles   {:.2f} MiB ({} B each)\n"
               "  contacts    {:.2f} MiB (~{} partners each, {} B per partner)\n"
               "  total       {:.2f} MiB\n",
               m.particle_bytes / 1048576.0, m.bytes_per_particle, m.contact_bytes / 1048576.0,
               m.partners_per_particle, m.bytes_per_partner, m.total() / 1048576.0);
    std::fflush(stdout);
    fmt::print("{}", describe_replica_cost(estimate_replica_cost(s, threads)));
    return 0;
}

}  // namespace hopper
