#include "sim/replica_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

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

ReplicaRun::ReplicaRun(const SceneDesc& scene, std::unique_ptr<Backend> backend, uint32_t replica,
                       const Comm& comm)
    : m_scene(scene), m_backend(std::move(backend)), m_replica(replica), m_comm(comm),
      m_pourer(scene, replica), m_params(make_sim_params(scene)) {
    SimState initial;
    initial.particles.rotation = derive_features(scene).friction;
    m_pourer.insert(initial.particles, -1e300);
    m_stage.inserted = m_pourer.inserted();
    m_backend->load(initial);
}

void ReplicaRun::restore(const StageState& stage, const SimState& state) {
    m_stage = stage;
    m_pourer.set_inserted(stage.inserted);
    m_backend->set_baffle(true);
    m_backend->load(state);
    m_backend->set_baffle(stage.baffle_closed);
}

void ReplicaRun::insert_particles(Real highest) {
    SimState state;
    m_backend->store(state);
    if (m_pourer.insert(state.particles, highest) == 0) return;
    m_stage.inserted = m_pourer.inserted();
    m_backend->load(state);
}

void ReplicaRun::open_baffle() {
    m_backend->set_baffle(false);
    m_stage.baffle_closed = false;
    m_stage.open_step = m_stage.counters.step;
    m_stage.exits_at_open = m_stage.counters.exits;
    m_stage.stage = Stage::Discharge;
}

void ReplicaRun::finish(EndReason reason) {
    m_stage.reason = reason;
    m_stage.stage = Stage::Done;
}

void ReplicaRun::watchdog(const Observation& obs) const {
    const int64_t nonfinite = m_comm.sum(obs.nonfinite), escaped = m_comm.sum(obs.escaped);
    const Real fastest = m_comm.max(obs.max_speed);
    const Real limit = m_params.speed_limit;
    if (nonfinite == 0 && escaped == 0 && fastest <= limit) return;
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
    throw UnstableRun(fmt::format(
        "the run went unstable at step {} (t = {:.6f} s, {} stage): {} particle(s) with NaN or "
        "infinite values, {} outside the funnel wall, fastest {:.4g} m/s against the limit "
        "{:.4g} m/s (10x the expected impact speed or the free-fall speed over a diameter); "
        "reduce time_step (see hopper info){}",
        m_stage.counters.step, time(), stage_name(m_stage.stage), nonfinite, escaped, fastest,
        limit, culprits));
}

void ReplicaRun::check(Observation& obs) {
    watchdog(obs);
    const int64_t step = m_stage.counters.step;
    const Real dt = m_scene.time_step;
    switch (m_stage.stage) {
        case Stage::Pour:
            if (!m_pourer.done()) {
                insert_particles(m_comm.max(obs.max_height));
                if (!m_pourer.done()) break;
            }
            m_stage.pour_end_step = step;
            if (m_scene.run_settle) m_stage.stage = Stage::Settle;
            else if (m_scene.run_discharge) open_baffle();
            else finish(EndReason::StagesDone);
            break;
        case Stage::Settle: {
            const int64_t active = m_comm.sum(obs.active);
            const Real energy = static_cast<Real>(m_comm.sum(obs.kinetic_energy)) *
                                m_params.energy_unit;
            const bool calm = active > 0 && energy / active < m_scene.settle_kinetic_energy;
            const bool limit = (step - m_stage.pour_end_step) * dt >= m_scene.settle_max_time;
            if (!calm && !limit) break;
            m_stage.settled = calm;
            if (m_scene.run_discharge) open_baffle();
            else finish(EndReason::StagesDone);
            break;
        }
        case Stage::Discharge: {
            if (m_comm.sum(obs.in_funnel) == 0) {
                finish(EndReason::Emptied);
                break;
            }
            const int64_t quiet_since = std::max(m_stage.counters.last_exit_step, m_stage.open_step);
            const bool silent = (step - quiet_since) * dt >= m_scene.clog_window;
            if (silent && m_comm.max(obs.max_speed_near_orifice) < m_scene.clog_speed) {
                finish(EndReason::Clogged);
                break;
            }
            if ((step - m_stage.open_step) * dt >= m_scene.discharge_time_limit)
                finish(EndReason::TimeLimit);
            break;
        }
        case Stage::Done: break;
    }
}

ReplicaResult ReplicaRun::run(const RunHooks& hooks) {
    const auto start = std::chrono::steady_clock::now();
    const int64_t every = m_scene.check_every;
    while (m_stage.stage != Stage::Done) {
        // stay on the check grid (a restart resumes exactly on it)
        const int64_t to_next = every - m_stage.counters.step % every;
        m_backend->advance(to_next, m_stage.counters);
        m_last = m_backend->observe();
        check(m_last);
        const int64_t step = m_stage.counters.step;
        if (hooks.on_snapshot && m_scene.snapshot_every > 0 && step % m_scene.snapshot_every == 0)
            hooks.on_snapshot(m_stage, *m_backend);
        if (hooks.on_check) hooks.on_check(m_stage, m_last);
        if (hooks.on_checkpoint && m_stage.stage != Stage::Done) hooks.on_checkpoint(m_stage, *m_backend);
    }
    const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
    return result(wall.count());
}

ReplicaResult ReplicaRun::result(Real wall_seconds) const {
    const Real dt = m_scene.time_step;
    const StageState& s = m_stage;
    ReplicaResult r;
    r.seed = m_scene.seed;
    r.replica = m_replica;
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
    } else {
        r.settle_time = (s.counters.step - pour_end) * dt;
    }
    r.particles_remaining = m_comm.sum(m_last.in_funnel);
    r.wall_seconds = wall_seconds;
    return r;
}

}  // namespace hopper
