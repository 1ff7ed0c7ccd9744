#include "sim/replica_cost.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <thread>

#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "scene/funnel_shape.hpp"
#include "scene/rough_floor.hpp"
#include "sim/backend.hpp"
#include "sim/pour.hpp"

namespace hopper {

namespace {

/// Time to fall `height` from a downward speed `speed` under gravity g.
double fall_time(double height, double speed, double g) {
    if (height <= 0) return 0;
    return (-speed + std::sqrt(speed * speed + 2 * g * height)) / g;
}

/// Seconds from one layer's entry to the next: the first stage check after the layer's
/// slowest grain has fallen below the clearance height.
double layer_interval(const PourPlan& plan, int64_t k, const SceneDesc& s) {
    const ParticleStore& p = plan.particles;
    double longest = 0;
    for (int64_t i = k > 0 ? plan.layer_end[k - 1] : 0; i < plan.layer_end[k]; ++i)
        longest = std::max(longest, fall_time(p.position[i].z - plan.clear_height, -p.velocity[i].z, s.gravity));
    const double check = s.check_every * s.time_step;
    return std::max(1.0, std::ceil(longest / check - 1e-9)) * check;
}

/// Height of the pile's top: the funnel filled to kSettledFraction with the scene's grains.
double pile_top(const SceneDesc& s) {
    const FunnelShape shape = funnel_shape(s);
    const double grains = s.count * std::numbers::pi / 6 * s.diameter * s.diameter * s.diameter;
    double lo = 0, hi = s.pour_height;
    for (int i = 0; i < 60; ++i) {
        const double mid = (lo + hi) / 2;
        (shape.volume_below(mid) * kSettledFraction < grains ? lo : hi) = mid;
    }
    return hi;
}

StageCost stage(const std::string& name, double seconds, double particles, const SceneDesc& s,
                std::string basis) {
    return {name, seconds, seconds / s.time_step, particles, std::move(basis)};
}

/// The grains of the scene on a face-centred cubic lattice just in contact (nearest neighbours
/// 1 - 1e-9 d apart: the forces negligible), inside the funnel from the bottom up: twelve
/// contacts per grain.
SimState contact_lattice(const SceneDesc& s) {
    const FunnelShape shape = funnel_shape(s);
    const double a = s.diameter * (1 - 1e-9) / std::sqrt(2.0), r = s.radius();  // the cubic cell's half
    SimState state;
    state.particles.rotation = derive_features(s).friction;
    const int half = static_cast<int>(std::ceil(shape.cylinder_radius / a));
    int64_t n = 0;
    for (double z = floor_top(s) + r * 1.001; n < s.count && z < 10 * s.pour_height; z += a)
        for (int iy = -half; iy <= half && n < s.count; ++iy)
            for (int ix = -half; ix <= half && n < s.count; ++ix) {
                const int iz = static_cast<int>(std::lround((z - floor_top(s) - r * 1.001) / a));
                if ((ix + iy + iz) % 2 != 0) continue;  // face-centred: 12 neighbours at a sqrt(2)
                const Vec3 x{ix * a, iy * a, z};
                if (!shape.contains(x, r * 1.001)) continue;
                // the whole lattice rising at kMovingSpeed: its contacts stay, and the neighbour
                // rows are rebuilt as often as in a discharge at this time step
                state.particles.append(n++, x, {0, 0, kMovingSpeed}, {}, r, s.particle_mass(), {0, 0, -s.gravity});
            }
    return state;
}

}  // namespace

std::vector<StageCost> expected_stages(const SceneDesc& s, StageCost& flow) {
    std::vector<StageCost> out;
    double pour = 0;
    if (s.pour_mode == PourMode::Layers) {
        const PourPlan plan = Pourer(s, 0).plan();
        for (int64_t k = 0; k + 1 < plan.layers(); ++k) pour += layer_interval(plan, k, s);
        out.push_back(stage("pour", pour, s.count, s,
                            fmt::format("{} layers entering as the last falls clear", plan.layers())));
    } else {
        out.push_back(stage("pour", 0, s.count, s, "one batch"));
    }
    if (s.run_settle) {
        if (s.settle_open_at > 0) {
            out.push_back(stage("settle", std::max(s.settle_open_at - pour, 0.0), s.count, s,
                                fmt::format("settle.open_at {:g} s", s.settle_open_at)));
        } else {
            const double top = pile_top(s);
            const double fall = s.pour_mode == PourMode::Layers ? fall_time(s.pour_height - top, s.pour_speed, s.gravity) : 0;
            const double settle = std::min(fall + kRelaxSeconds, s.settle_max_time);
            out.push_back(stage("settle", settle, s.count, s,
                                fmt::format("the last layer's fall to the pile top at {:.1f} d ({:.3f} s), "
                                            "{:g} s at rest", top / s.diameter, fall, kRelaxSeconds)));
        }
    }
    if (s.run_discharge) {
        const bool early = s.stop_at_rest && s.rest_speed > 0;
        const double window = early ? s.rest_window : s.clog_window;
        out.push_back(stage("discharge", std::min(kStartupClogSeconds + window, s.discharge_time_limit), s.count, s,
                            fmt::format("a start-up clog: {:g} s of flow, then the {} window {:g} s",
                                        kStartupClogSeconds, early ? "early rule's" : "clog", window)));
        flow = stage("discharge", s.discharge_time_limit, s.count, s, "a sustained flow to the time limit");
    }
    return out;
}

ReplicaCost replica_cost(const SceneDesc& scene, int threads, double step_seconds) {
    ReplicaCost c;
    c.stages = expected_stages(scene, c.flow);
    c.threads = threads;
    c.particles = scene.count;
    c.step_seconds = step_seconds;
    return c;
}

double measure_step_seconds(const SceneDesc& scene, int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    auto backend = make_cpu_backend(derive_features(scene), make_sim_params(scene));
    SimState lattice = contact_lattice(scene);
    backend->load(lattice);
    backend->set_baffle(true);
    StepCounters counters;
    backend->advance(20, counters);  // the neighbour rows built, the threads started
    int64_t steps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    double elapsed = 0;
    while (elapsed < 0.5 && steps < 20000) {
        backend->advance(50, counters);
        steps += 50;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    omp_set_num_threads(before);
    return elapsed / steps * scene.count / std::max<double>(lattice.particles.size(), 1);
}

ReplicaCost estimate_replica_cost(const SceneDesc& scene, int threads) {
    threads = threads > 0 ? threads : omp_get_max_threads();
    return replica_cost(scene, threads, measure_step_seconds(scene, threads));
}

double ReplicaCost::wall_seconds(const StageCost& s) const {
    return s.steps * step_seconds * s.mean_particles / std::max<double>(particles, 1);
}

double ReplicaCost::clog_wall_seconds() const {
    double sum = 0;
    for (const StageCost& s : stages) sum += wall_seconds(s);
    return sum;
}

double ReplicaCost::flow_wall_seconds() const {
    double sum = 0;
    for (const StageCost& s : stages) sum += wall_seconds(s.stage == "discharge" ? flow : s);
    return sum;
}

double ReplicaCost::particle_steps(bool as_flow) const {
    double sum = 0;
    for (const StageCost& s : stages) {
        const StageCost& t = as_flow && s.stage == "discharge" ? flow : s;
        sum += t.steps * t.mean_particles;
    }
    return sum;
}

const std::vector<KnownCardRate>& known_card_rates() {
    // bench/results/cuda.md, "Speed": hopper bench --backend cuda on input/flat_D3.yaml's
    // settled pile, the replica pool at R = 1024 (2026-12-13)
    static const std::vector<KnownCardRate> rates{{"NVIDIA H100 80GB HBM3", 1.835e9}};
    return rates;
}

std::string shared_cpu_note(int threads) {
    double load = 0;
    const unsigned cores = std::thread::hardware_concurrency();
    if (cores == 0 || getloadavg(&load, 1) != 1 || load <= cores - threads + 0.75) return "";
    return fmt::format("note: the load average is {:.1f} on {} cores: other work shares this CPU, and unless "
                       "it runs at a lower priority (nice) the step was timed slower than on free cores "
                       "(OpenMP threads that wait for a core lose most: beside other work a study runs "
                       "best on --threads 1)\n",
                       load, cores);
}

std::string describe_replica_cost(const ReplicaCost& c) {
    std::string out = fmt::format(
        "cost of one replica (this CPU, {} thread{}: a step of all {} grains measured at {:.3f} ms)\n",
        c.threads, c.threads == 1 ? "" : "s", c.particles, 1e3 * c.step_seconds);
    out += shared_cpu_note(c.threads);
    auto line = [&](const StageCost& s) {
        out += fmt::format("  {:<10}{:>8.3f} s {:>10.0f} steps {:>8.1f} s wall   {}\n", s.stage, s.seconds,
                           s.steps, c.wall_seconds(s), s.basis);
    };
    for (const StageCost& s : c.stages) line(s);
    if (!c.flow.stage.empty()) line(c.flow);
    out += fmt::format("  a replica: {:.0f} s if it clogs at start-up, {:.0f} s if it flows to the time "
                       "limit; {:.0f} / {:.0f} per core-hour\n",
                       c.clog_wall_seconds(), c.flow_wall_seconds(), 3600 / (c.clog_wall_seconds() * c.threads),
                       3600 / (c.flow_wall_seconds() * c.threads));
    for (const KnownCardRate& k : known_card_rates())
        out += fmt::format("  on an {} (a full replica pool, {:.3g} particle-steps/s): {:.2f} s / {:.2f} s "
                           "per replica, {:.0f} / {:.0f} replicas per GPU-hour\n",
                           k.card, k.particle_steps_per_second, c.particle_steps(false) / k.particle_steps_per_second,
                           c.particle_steps(true) / k.particle_steps_per_second,
                           3600 * k.particle_steps_per_second / c.particle_steps(false),
                           3600 * k.particle_steps_per_second / c.particle_steps(true));
    return out;
}

}  // namespace hopper
