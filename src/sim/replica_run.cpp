#include "sim/replica_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "model/features.hpp"
#include "physics/particle_forces.hpp"
#include "sim/run_limits.hpp"

namespace hopper {

const char* stage_name(Stage s) {
    switch (s) {
        case Stage::Pour: return "pour";
        case Stage::Settle: return "settle";
        case Stage::Discharge: return "discharge";
        case Stage::Done: return "done";
    }
    return "?";
}

const char* end_reason_name(EndReason r) {
    switch (r) {
        case EndReason::None: return "none";
        case EndReason::Clogged: return "clogged";
        case EndReason::Emptied: return "emptied";
        case EndReason::TimeLimit: return "time_limit";
        case EndReason::StagesDone: return "stages_done";
    }
    return "?";
}

const Comm& ReplicaRun::serial_comm() {
    static const SerialComm comm;
    return comm;
}

StageRules make_stage_rules(const SceneDesc& scene, const SimParams& params) {
    StageRules r;
    r.dt = scene.time_step;
    r.run_settle = scene.run_settle;
    r.run_discharge = scene.run_discharge;
    r.pour_clear_height = Pourer(scene, 0).clear_height();
    r.settle_kinetic_energy = scene.settle_kinetic_energy;
    r.settle_max_time = scene.settle_max_time;
    r.open_at = scene.settle_open_at;
    r.clog_window = scene.clog_window;
    r.clog_speed = scene.clog_speed;
    r.rest_window = scene.rest_window;
    r.rest_speed = scene.rest_speed;
    r.stop_at_rest = scene.stop_at_rest;
    r.discharge_time_limit = scene.discharge_time_limit;
    r.energy_unit = params.energy_unit;
    return r;
}

ReplicaRun::ReplicaRun(const SceneDesc& scene, std::unique_ptr<Backend> backend, uint32_t replica,
                       const Comm& comm)
    : m_scene(scene), m_backend(std::move(backend)), m_replica(replica), m_comm(comm),
      m_plan(Pourer(scene, replica).plan()), m_params(make_sim_params(scene)),
      m_rules(make_stage_rules(scene, m_params)), m_energy_watchdog(scene, m_params.energy_unit) {
    SimState initial;
    initial.particles.rotation = derive_features(scene).friction;
    m_plan.append_layer(0, initial.particles);
    m_layers_in = 1;
    m_stage.inserted = m_plan.layer_end[0];
    m_backend->load(initial);
}

void ReplicaRun::restore(const StageState& stage, const SimState& state) {
    m_stage = stage;
    m_layers_in = m_plan.layers_in(stage.inserted);
    // the baffle as it was, set before the state is loaded: an opening here must not drop the
    // histories of the restored contacts (a grain over the orifice now touches the rim)
    m_backend->set_baffle(true);
    m_backend->set_baffle(stage.baffle_closed);
    m_backend->load(state);
}

void ReplicaRun::open_settled(const ReplicaSnapshot& pack) {
    restore(pack.stage, pack.state);
    m_stage = open_pack(pack.stage);
    m_backend->set_baffle(false);  // the baffle's contacts of this scene's orifice go
}

void ReplicaRun::insert_next_layer() {
    const auto t0 = std::chrono::steady_clock::now();
    SimState state;
    m_backend->store(state);
    m_plan.append_layer(m_layers_in, state.particles);
    m_stage.inserted = m_plan.layer_end[m_layers_in];
    ++m_layers_in;
    m_backend->load(state);
    m_insert_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ReplicaRun::watchdog(const Observation& obs) const {
    Observation totals;
    totals.nonfinite = m_comm.sum(obs.nonfinite);
    totals.escaped = m_comm.sum(obs.escaped);
    totals.max_speed = m_comm.max(obs.max_speed);
    totals.max_overlap = m_comm.max(obs.max_overlap);
    const Real limit = m_params.speed_limit;
    const Breach breach = breached_limit(totals, limit);
    if (breach == Breach::kNone) return;
    if (breach == Breach::kOverlap) overlap_watchdog(totals);
    SimState state;
    m_backend->store(state);
    const ParticleStore& p = state.particles;
    std::string culprits;
    int listed = 0;
    for (std::size_t i = 0; i < p.size() && listed < 5; ++i) {
        const Real v = norm(p.velocity[i]);
        const Vec3 x = p.position[i];
        const bool outside = outside_cylinder(m_params.funnel, x, p.radius[i]);
        if (!p.active[i] || (std::isfinite(v) && std::isfinite(norm(x)) && v <= limit && !outside))
            continue;
        culprits += fmt::format("\n  particle {} at ({:.6g}, {:.6g}, {:.6g}) m, speed {:.4g} m/s", p.id[i],
                                p.position[i].x, p.position[i].y, p.position[i].z, v);
        ++listed;
    }
    throw UnstableRun(fmt::format("the run went unstable at step {} (t = {:.6f} s, {} stage): {}{}",
                                  m_stage.counters.step, time(), stage_name(m_stage.stage),
                                  breach_message(breach, totals, limit), culprits));
}

/// A contact deeper than kMaxOverlapRatio of a radius: stops with the deepest particles.
void ReplicaRun::overlap_watchdog(const Observation& totals) const {
    SimState state;
    m_backend->store(state);
    const ParticleStore& p = state.particles;
    std::string culprits;
    if (state.rows.rows() == p.size()) {
        const ParticleView view = view_of(p, true);
        const bool closed = m_stage.baffle_closed;
        const Features features = derive_features(m_scene);
        int listed = 0;
        for (std::size_t i = 0; i < p.size() && listed < 5; ++i) {
            const RowView row{state.rows.partner.data(), nullptr, state.rows.row_start[i], 1,
                              static_cast<int32_t>(state.rows.row_start[i + 1] - state.rows.row_start[i])};
            bool ghost_partner = false;  // a partner on another rank (index -1): skip the pairs
            for (int32_t e = 0; e < row.count; ++e) ghost_partner |= row.partner[row.begin + e] < 0;
            const RowView safe = ghost_partner ? RowView{nullptr, nullptr, 0, 1, 0} : row;
            const Real r = dispatch_features(features, [&](auto fs) {
                return max_overlap_ratio<decltype(fs)>(m_params.funnel, closed, view, i, safe);
            });
            if (!p.active[i] || r <= kMaxOverlapRatio) continue;
            culprits += fmt::format("\n  particle {} at ({:.6g}, {:.6g}, {:.6g}) m overlaps by {:.3g} of its radius",
                                    p.id[i], p.position[i].x, p.position[i].y, p.position[i].z, r);
            ++listed;
        }
    }
    throw UnstableRun(fmt::format("the run went unstable at step {} (t = {:.6f} s, {} stage): {}{}",
                                  m_stage.counters.step, time(), stage_name(m_stage.stage),
                                  breach_message(Breach::kOverlap, totals, m_params.speed_limit), culprits));
}

/// Energy from nowhere in the closed, settling pile (ClosedEnergyWatchdog) stops the run.
void ReplicaRun::closed_system_watchdog(int64_t kinetic, int64_t potential, int64_t active) {
    const std::string grew = m_energy_watchdog.look(m_stage, kinetic, potential, active);
    if (!grew.empty())
        throw UnstableRun(fmt::format("the run went unstable at step {} (t = {:.6f} s, settle "
                                      "stage): {}; reduce time_step (see hopper info)",
                                      m_stage.counters.step, time(), grew));
}

void ReplicaRun::check(Observation& obs) {
    watchdog(obs);
    // totals over every rank: what the stage machine decides on
    Observation total = obs;
    total.active = m_comm.sum(obs.active);
    total.in_funnel = m_comm.sum(obs.in_funnel);
    total.kinetic_energy = m_comm.sum(obs.kinetic_energy);
    total.max_height = m_comm.max(obs.max_height);
    total.max_speed_near_orifice = m_comm.max(obs.max_speed_near_orifice);
    closed_system_watchdog(total.kinetic_energy, m_comm.sum(obs.potential_energy), total.active);
    const StageDecision d = stage_update(m_rules, m_stage, total, m_plan.layers() - m_layers_in);
    if (d.insert_layer) insert_next_layer();
    if (d.open_baffle) m_backend->set_baffle(false);
}

ReplicaResult ReplicaRun::run(const RunHooks& hooks) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const int64_t every = m_scene.check_every;
    auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
    while (m_stage.stage != Stage::Done) {
        const Stage stage = m_stage.stage;
        m_profiler.begin(stage, m_stage.counters, m_backend->rebuild_seconds(), m_insert_seconds);
        const auto t0 = Clock::now();
        // stay on the check grid (a restart resumes exactly on it)
        const int64_t to_next = every - m_stage.counters.step % every;
        m_backend->advance(to_next, m_stage.counters);
        const auto t1 = Clock::now();
        m_last = m_backend->observe();
        check(m_last);
        const auto t2 = Clock::now();
        m_profiler.end(m_stage.counters, m_backend->rebuild_seconds(), m_insert_seconds, seconds(t0, t2),
                       seconds(t1, t2));
        if (m_stage.stage != stage && m_comm.size() == 1) {  // the stage's end: its neighbours
            SimState state;
            m_backend->store(state);
            m_profiler.stage_ended(state);
        }
        const int64_t step = m_stage.counters.step;
        if (hooks.on_snapshot && m_scene.snapshot_every > 0 && step % m_scene.snapshot_every == 0)
            hooks.on_snapshot(m_stage, *m_backend);
        if (hooks.on_check) hooks.on_check(m_stage, m_last);
        if (hooks.on_checkpoint && m_stage.stage != Stage::Done) hooks.on_checkpoint(m_stage, *m_backend);
        if (hooks.suspend && m_stage.stage != Stage::Done && hooks.suspend(m_stage, *m_backend)) break;
    }
    if (m_stage.stage == Stage::Done) m_profiler.finish(m_stage.reason);
    const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
    return make_result(m_stage, m_scene.time_step, m_scene.seed, m_replica,
                       m_comm.sum(m_last.in_funnel), wall.count());
}

ReplicaResult make_result(const StageState& s, Real dt, uint64_t seed, int64_t replica,
                          int64_t in_funnel, Real wall_seconds) {
    ReplicaResult r;
    r.seed = seed;
    r.replica = replica;
    r.reason = s.reason;
    r.censored = s.reason == EndReason::Emptied || s.reason == EndReason::TimeLimit;
    r.steps = s.counters.step;
    r.settled = s.settled;
    const int64_t pour_end = s.pour_end_step >= 0 ? s.pour_end_step : s.counters.step;
    r.pour_time = pour_end * dt;
    if (s.open_step >= 0) {
        r.settle_time = (s.open_step - pour_end) * dt;
        r.discharge_time = (s.counters.step - s.open_step) * dt;
        r.avalanche_size = s.counters.exits - s.exits_at_open;
        if (s.reason == EndReason::Clogged)
            r.clog_time = (std::max(s.counters.last_exit_step, s.open_step) - s.open_step) * dt;
        if (s.rest_step >= 0) {
            r.rest_avalanche_size = s.rest_exits;
            r.rest_time = (s.rest_step - s.open_step) * dt;
        }
    } else {
        r.settle_time = (s.counters.step - pour_end) * dt;
    }
    r.particles_remaining = in_funnel;
    r.wall_seconds = wall_seconds;
    return r;
}

}  // namespace hopper
