#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cstring>
#include <filesystem>

#include "app/commands.hpp"
#include "backends/backend_factory.hpp"
#include "core/error.hpp"
#include "decomposition/decomposed_backend.hpp"
#include "io/checkpoint.hpp"
#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "sim/backend.hpp"
#include "sim/replica_run.hpp"

namespace hopper {

namespace {

struct Timing {
    double us_per_step = 0;
    double particle_steps_per_s = 0;
    int64_t particles = 0;
    double rebuilds_per_1000 = 0;  ///< neighbour rebuilds per 1000 steps
};

Timing time_steps(Backend& backend, StepCounters& c, int64_t steps) {
    const int64_t n = backend.observe().active, rebuilds = c.rebuilds;
    const auto t0 = std::chrono::steady_clock::now();
    backend.advance(steps, c);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {1e6 * s / steps, n * steps / s, n, 1000.0 * (c.rebuilds - rebuilds) / steps};
}

/// The settled pile of the scene (its own pour and settle stages), cached in `path`.
SimState settled_pile(const SceneDesc& scene, const std::string& path, BackendKind kind) {
    if (std::filesystem::exists(path)) {
        try {
            return read_checkpoint(path, scene).state;
        } catch (const RunError&) {
            fmt::print("# {} is not a pile of this scene; pouring a new one\n", path);
        }
    }
    SceneDesc pour = scene;
    pour.run_discharge = false;
    fmt::print("# pouring and settling the pile once (cached in {}) ...\n", path);
    std::fflush(stdout);
    ReplicaRun run(pour, make_backend(kind, derive_features(pour), make_sim_params(pour)));
    const ReplicaResult r = run.run();
    SimState state;
    run.backend().store(state);
    write_checkpoint(path, scene, run.stage(), state);
    fmt::print("# pile ready: {:.3f} s poured + {:.3f} s settled, {} steps, {:.0f} s wall\n",
               r.pour_time, r.settle_time, r.steps, r.wall_seconds);
    return state;
}

/// The same pile without the fields a frictionless scene does not have.
SimState without_friction(const SimState& s) {
    SimState out = s;
    out.particles.rotation = false;
    out.particles.omega.clear();
    out.particles.torque.clear();
    out.particles.wall_history.clear();
    out.rows.history.clear();
    return out;
}

/// Touching particle-particle pairs per particle (coordination number).
double coordination(const SimState& s) {
    const ParticleStore& p = s.particles;
    int64_t touching = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int64_t k = s.rows.row_start[i]; k < s.rows.row_start[i + 1]; ++k) {
            const int32_t j = s.rows.partner[k];
            if (norm(p.position[i] - p.position[j]) < p.radius[i] + p.radius[j]) ++touching;
        }
    return static_cast<double>(touching) / std::max<std::size_t>(p.size(), 1);
}

/// Listed partners per particle (rows include non-touching pairs within the skin).
double listed_per_particle(const SimState& s) {
    return static_cast<double>(s.rows.partner.size()) / std::max<std::size_t>(s.particles.size(), 1);
}

/// Settling then discharge timings of one backend on the pile: `warmup` untimed steps, `steps`
/// timed; the baffle removed, `discharge_lead` untimed steps, `steps` timed.
struct StageTimings {
    Timing settle, discharge;
    double z_settle = 0, z_discharge = 0;  ///< coordination numbers when each was timed
    double listed_settle = 0;              ///< listed partners per particle when settling was timed
};

StageTimings time_stages(Backend& backend, const SimState& start, const BenchOptions& o) {
    StageTimings r;
    backend.load(start);
    StepCounters c;
    backend.advance(o.warmup_steps, c);
    SimState now;
    backend.store(now);
    r.z_settle = coordination(now);
    r.listed_settle = listed_per_particle(now);
    r.settle = time_steps(backend, c, o.steps);
    if (o.settling_only) return r;
    backend.set_baffle(false);
    backend.advance(o.discharge_lead_steps, c);
    backend.store(now);
    r.z_discharge = coordination(now);
    r.discharge = time_steps(backend, c, o.steps);
    return r;
}

/// The fewest bytes of device memory one particle-step moves with the CUDA backend's layout,
/// in double precision with friction (each array read or written once per kernel; partners'
/// fields assumed to come from cache): kick+drift reads x, v, f, omega, torque, the reference
/// position, mass, radius and two flag bytes and writes x, v, omega (234 B); the force kernel
/// reads the cell-order index, its own x, v, omega, radius, mass and row length, reads and
/// writes the three wall histories, writes force and torque (293 B), and per listed partner
/// reads its index and reads and writes the tangential history (52 B). The second half kick
/// runs fused at the start of the next kick+drift, on the values that kernel loads anyway, so
/// it adds nothing.
double bytes_per_particle_step(double listed) { return 234 + 293 + 52 * listed; }

/// The settling and discharge rows of one backend in the GPU one-scene table.
void print_one_scene_rows(const std::string& name, const StageTimings& st) {
    for (const auto& [stage, t, z] : {std::tuple{"settling", st.settle, st.z_settle},
                                      std::tuple{"discharge", st.discharge, st.z_discharge}})
        fmt::print("| {} | {} | {} | {:.2f} | {:.1f} | {:.2f} | {:.3e} |\n", name, stage,
                   t.particles, z, t.rebuilds_per_1000, t.us_per_step, t.particle_steps_per_s);
    std::fflush(stdout);
}

/// GPU tables: one scene on the Backend interface (settling and discharge), then the replica
/// pool's throughput for each pool size.
void bench_cuda(const BenchOptions& o, const SceneDesc& base, const SimState& pile) {
    fmt::print("# card: {}; device-to-device copy {:.0f} GB/s (read + write, 1 GiB)\n",
               cuda_device_name(), cuda_copy_bandwidth() / 1e9);
    fmt::print("\n## one scene ({} particles), CUDA graphs, precision {}\n\n", pile.particles.size(),
               precision_name(base.precision));
    fmt::print("| variant | stage | particles | contacts/particle | rebuilds/1000 steps | us/step "
               "| particle-steps/s |\n|---|---|---|---|---|---|---|\n");
    double listed = 0;  // of the friction variant's rows (a cached pile keeps none)
    for (const bool friction : {true, false}) {
        if (!friction && o.settling_only) break;
        SceneDesc scene = base;
        if (!friction) scene.particle.friction = scene.wall.friction = 0;
        const SimState start = friction ? pile : without_friction(pile);
        auto backend = make_backend(BackendKind::Cuda, derive_features(scene), make_sim_params(scene));
        const StageTimings st = time_stages(*backend, start, o);
        if (friction) listed = st.listed_settle;
        print_one_scene_rows(friction ? "friction" : "frictionless", st);
    }
    // the CPU backend on the same pile, every host thread, for the ratio
    auto cpu = make_cpu_backend(derive_features(base), make_sim_params(base));
    print_one_scene_rows(fmt::format("friction, CPU ({} threads)", omp_get_max_threads()),
                         time_stages(*cpu, pile, o));
    const double bytes = bytes_per_particle_step(listed);
    fmt::print("\n## replica pool, settled pile in every slot, friction, precision {}\n\n"
               "# {:.1f} listed partners per particle: at least {:.0f} bytes per particle-step\n\n",
               precision_name(base.precision), listed, bytes);
    fmt::print("| replicas | particles | us/step | particle-steps/s | GB/s at least | device memory "
               "(MB) | bytes/particle |\n|---|---|---|---|---|---|---|\n");
    for (const int R : o.replicas) {
        const std::size_t before = cuda_device_memory().used;
        auto pool = make_replica_pool(BackendKind::Cuda, base, R);
        pool->load_all(pile, /*baffle_closed=*/true);
        pool->advance_all(o.warmup_steps);
        const std::size_t held = cuda_device_memory().used - before;
        const auto t0 = std::chrono::steady_clock::now();
        pool->advance_all(o.steps);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const int64_t n = R * static_cast<int64_t>(pile.particles.size());
        const double pss = static_cast<double>(n) * o.steps / s;
        fmt::print("| {} | {} | {:.2f} | {:.3e} | {:.0f} | {:.0f} | {:.0f} |\n", R, n,
                   1e6 * s / o.steps, pss, pss * bytes / 1e9, held / 1e6,
                   static_cast<double>(held) / n);
        std::fflush(stdout);
    }
}

/// Large single scenes on the GPU (`--large`): each from its own pile, poured as a loose
/// lattice released in place (layers would take most of the run) and settled for at most
/// kLargeSettleTime (cached beside the scene's pile), then timed like the one-scene table; with
/// the device memory the backend holds, and the largest scene of this kind the card's free
/// memory would hold at that cost per particle.
constexpr Real kLargeSettleTime = 0.3;  // s

void bench_large(const BenchOptions& o, Precision precision) {
    if (o.large_scenes.empty()) return;
    fmt::print("\n## large scenes, one backend each, friction, precision {}\n\n"
               "# the pile: a loose lattice released in place, settled for at most {:g} s; {} "
               "untimed + {} timed steps\n\n",
               precision_name(precision), kLargeSettleTime, o.warmup_steps, o.steps);
    fmt::print("| scene | particles | contacts/particle | rebuilds/1000 steps | us/step | "
               "particle-steps/s | device memory (MB) | bytes/particle | largest that fits |\n"
               "|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& path : o.large_scenes) {
        SceneDesc scene = load_scene(path);
        scene.precision = precision;
        if (scene.pour_mode == PourMode::Layers) {
            scene.pour_mode = PourMode::Lattice;
            scene.pour_height *= 1.6;  // the loose lattice is taller than the poured pile
        }
        scene.settle_max_time = std::min(scene.settle_max_time, kLargeSettleTime);
        const SimState pile = settled_pile(
            scene, std::filesystem::path(path).stem().string() + ".lattice-pile.h5", BackendKind::Cuda);
        const DeviceMemory before = cuda_device_memory();
        auto backend = make_backend(BackendKind::Cuda, derive_features(scene), make_sim_params(scene));
        backend->load(pile);
        StepCounters c;
        backend->advance(o.warmup_steps, c);
        const std::size_t held = cuda_device_memory().used - before.used;
        SimState now;
        backend->store(now);
        const Timing t = time_steps(*backend, c, o.steps);
        const double per_particle = static_cast<double>(held) / pile.particles.size();
        fmt::print("| {} | {} | {:.2f} | {:.1f} | {:.1f} | {:.3e} | {:.0f} | {:.0f} | {:.2e} |\n",
                   std::filesystem::path(path).filename().string(), t.particles, coordination(now),
                   t.rebuilds_per_1000, t.us_per_step, t.particle_steps_per_s, held / 1e6,
                   per_particle, (before.total - before.used) / per_particle);
        std::fflush(stdout);
    }
}

/// One rank's share of a decomposition benchmark.
struct RankTiming {
    double us_per_step, halo_fraction, migration_fraction;
    int64_t owned, ghosts, cost, rebuilds;
    int64_t ghosts_sent, refresh_bytes, migrants, rebuild_bytes;  ///< sent to other ranks
};

/// The scene from a lattice pile, decomposed over the ranks of world_comm() with cost-balanced
/// slabs and with the METIS map: time per step (slowest rank), the share of halo refreshes
/// and of rebuilds with migration, the load imbalance (max/mean of particles + contacts) and
/// the ghosts of each rank. Rank 0 prints the table.
int bench_decomposition(const BenchOptions& o) {
    const Comm& comm = world_comm();
    SceneDesc scene = load_scene(o.scene);
    scene.pour_mode = PourMode::Lattice;  // a loose pile in place, no pouring
    scene.pour_height *= 1.6;             // the loose lattice is taller than the poured pile
    const Features f = derive_features(scene);
    const SimParams prm = make_sim_params(scene);
    SimState pile;
    pile.particles.rotation = f.friction;
    Pourer(scene, 0).insert(pile.particles, -1e300);
    const OwnershipMap slabs_even = default_slab_map(prm, comm.size());
    const std::vector<double> cost =
        cell_costs(slabs_even.grid, pile.particles.position, std::vector<int64_t>{});
    std::vector<std::pair<std::string, OwnershipMap>> maps{
        {"slabs", make_slab_map(slabs_even.grid, cost, comm.size())}};
#ifdef HOPPER_WITH_METIS
    maps.push_back({"graph (METIS)", make_graph_map(slabs_even.grid, cost, comm.size())});
#endif
    if (comm.rank() == 0) {
        fmt::print("# decomposition benchmark: {} from a lattice pile ({} particles), {} rank(s), "
                   "{} untimed + {} timed steps, one thread per rank\n",
                   o.scene, pile.particles.size(), comm.size(), o.warmup_steps, o.steps);
        fmt::print("| map | ranks | us/step | halo % | migration % | imbalance | rebuilds | "
                   "particles per rank | ghosts per rank |\n|---|---|---|---|---|---|---|---|---|\n");
    }
    std::string exchange;  // the second table, what the largest sender sends
    for (const auto& [name, map] : maps) {
        auto backend = make_decomposed_cpu_backend(f, prm, comm, map);
        backend->load(pile);
        StepCounters c;
        backend->advance(o.warmup_steps, c);
        const DecompositionStats a = backend->stats();
        backend->advance(o.steps, c);
        const DecompositionStats b = backend->stats();
        const double step = b.step_seconds - a.step_seconds;
        const RankTiming mine{1e6 * step / o.steps, (b.halo_seconds - a.halo_seconds) / step,
                              (b.migration_seconds - a.migration_seconds) / step, b.owned,
                              b.ghosts, b.owned + b.contacts, b.rebuilds - a.rebuilds,
                              b.ghosts_sent, b.refresh_bytes, b.migrants - a.migrants,
                              b.rebuild_bytes - a.rebuild_bytes};
        std::vector<char> bytes(sizeof mine);
        std::memcpy(bytes.data(), &mine, sizeof mine);
        const std::vector<char> all = comm.gather(bytes);
        if (comm.rank() != 0) continue;
        std::vector<RankTiming> t(all.size() / sizeof(RankTiming));
        std::memcpy(t.data(), all.data(), all.size());
        double slowest = 0, halo = 0, migration = 0, total_cost = 0, max_cost = 0;
        int64_t sent = 0, refresh = 0, migrants = 0, rebuild_bytes = 0;  // largest over the ranks
        std::string owned, ghosts;
        for (const RankTiming& r : t) {
            slowest = std::max(slowest, r.us_per_step);
            halo = std::max(halo, r.halo_fraction);
            migration = std::max(migration, r.migration_fraction);
            total_cost += r.cost;
            max_cost = std::max<double>(max_cost, r.cost);
            owned += (owned.empty() ? "" : " / ") + std::to_string(r.owned);
            ghosts += (ghosts.empty() ? "" : " / ") + std::to_string(r.ghosts);
            sent = std::max(sent, r.ghosts_sent);
            refresh = std::max(refresh, r.refresh_bytes);
            migrants = std::max(migrants, r.migrants);
            rebuild_bytes = std::max(rebuild_bytes, r.rebuild_bytes);
        }
        fmt::print("| {} | {} | {:.0f} | {:.1f} | {:.1f} | {:.3f} | {} | {} | {} |\n", name,
                   comm.size(), slowest, 100 * halo, 100 * migration,
                   max_cost / (total_cost / t.size()), t[0].rebuilds, owned, ghosts);
        const double rebuilds = std::max<int64_t>(t[0].rebuilds, 1);
        exchange += fmt::format("| {} | {} | {:.0f} | {} | {} | {:.0f} | {:.0f} |\n", name,
                                comm.size(), o.steps / rebuilds, sent, refresh,
                                migrants / rebuilds, rebuild_bytes / rebuilds);
        std::fflush(stdout);
    }
    if (comm.rank() == 0)
        fmt::print("\nWhat the largest sender sends to other ranks (the timed steps):\n\n"
                   "| map | ranks | steps per rebuild | ghost refreshes per step | refresh bytes "
                   "per step | migrants per rebuild | bytes per rebuild |\n"
                   "|---|---|---|---|---|---|---|\n{}",
                   exchange);
    return 0;
}

/// CPU tables: settling and discharge, with and without friction, on each thread count.
void bench_cpu(const BenchOptions& o, const SceneDesc& base, const SimState& pile) {
    fmt::print("# settling: {} untimed + {} timed steps on the settled pile; discharge: {} steps "
               "after opening, then {} timed\n",
               o.warmup_steps, o.steps, o.discharge_lead_steps, o.steps);
    fmt::print("\n## precision {}\n\n", precision_name(base.precision));
    fmt::print("| variant | threads | stage | particles | contacts/particle | rebuilds/1000 steps "
               "| us/step | particle-steps/s |\n|---|---|---|---|---|---|---|---|\n");
    for (const bool friction : {true, false}) {
        if (!friction && o.settling_only) break;
        SceneDesc scene = base;
        if (!friction) scene.particle.friction = scene.wall.friction = 0;
        const Features f = derive_features(scene);
        const SimParams params = make_sim_params(scene);
        const SimState start = friction ? pile : without_friction(pile);
        for (const int threads : o.threads) {
            omp_set_num_threads(threads);
            auto backend = make_cpu_backend(f, params);
            const StageTimings st = time_stages(*backend, start, o);
            const char* name = friction ? "friction" : "frictionless";
            for (const auto& [stage, t, z] : {std::tuple{"settling", st.settle, st.z_settle},
                                              std::tuple{"discharge", st.discharge, st.z_discharge}}) {
                if (o.settling_only && std::string(stage) != "settling") continue;
                fmt::print("| {} | {} | {} | {} | {:.2f} | {:.1f} | {:.1f} | {:.3e} |\n", name,
                           threads, stage, t.particles, z, t.rebuilds_per_1000, t.us_per_step,
                           t.particle_steps_per_s);
            }
            std::fflush(stdout);
        }
    }
}

}  // namespace

/// `--replica`: whole replicas of the scene (its seed, replica 0), one per thread count, each
/// with the profile of where its wall time went (sim/stage_profile.hpp).
int bench_replica(const BenchOptions& o) {
    const SceneDesc scene = load_scene(o.scene);
    fmt::print("# hopper replica benchmark: {} ({} particles, D = {:.2f} d, dt = {:.2e} s, skin {:.3g} d)\n",
               o.scene, scene.count, scene.orifice_diameter / scene.diameter, scene.time_step,
               scene.neighbor_skin / scene.diameter);
    for (const int threads : o.threads) {
        set_threads(threads);
        ReplicaRun run(scene, make_cpu_backend(derive_features(scene), make_sim_params(scene)));
        const ReplicaResult r = run.run();
        fmt::print("\n## {} thread{}: s = {}{}, {} steps, {:.1f} s wall\n\n{}", threads, threads == 1 ? "" : "s",
                   r.avalanche_size, r.censored ? " (censored)" : "", r.steps, r.wall_seconds,
                   describe_stage_profile(run.profile()));
        std::fflush(stdout);
    }
    return 0;
}

int bench_command(const BenchOptions& o) {
    if (o.decomposition) return bench_decomposition(o);
    if (o.replica) return bench_replica(o);
    if (o.accuracy) return bench_accuracy(o);
    const SceneDesc scene_as_written = load_scene(o.scene);
    const BackendKind kind = parse_backend(o.backend);
    const std::string pile_path = o.pile.empty()
        ? std::filesystem::path(o.scene).stem().string() + ".pile.h5" : o.pile;
    fmt::print("# hopper {} benchmark: {} ({} particles, D = {:.2f} d, theta = {:g} deg, "
               "dt = {:.1e} s)\n",
               backend_name(kind), o.scene, scene_as_written.count,
               scene_as_written.orifice_diameter / scene_as_written.diameter,
               scene_as_written.cone_angle_deg, scene_as_written.time_step);
    // one pile (poured in the scene's own precision) for every precision mode compared
    const SimState pile = settled_pile(scene_as_written, pile_path, kind);
    std::vector<std::string> modes = o.precisions;
    if (modes.empty()) modes.push_back(precision_name(scene_as_written.precision));
    for (const std::string& mode : modes) {
        SceneDesc base = scene_as_written;
        base.precision = *precision_from_name(mode);  // the option accepts only the three names
        if (kind == BackendKind::Cuda) {
            bench_cuda(o, base, pile);
            bench_large(o, base.precision);
        } else {
            bench_cpu(o, base, pile);
        }
    }
    return 0;
}

}  // namespace hopper
