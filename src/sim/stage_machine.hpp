#pragma once
#include <cstdint>

#include "core/host_device.hpp"
#include "sim/observation.hpp"
#include "sim/replica_result.hpp"

namespace hopper {

/// Counters a backend updates while stepping (integers only: exact whatever the thread count).
struct StepCounters {
    int64_t step = 0;             ///< steps taken since t = 0
    int64_t exits = 0;            ///< particles counted out of the orifice so far
    int64_t last_exit_step = -1;  ///< step of the latest exit
    int64_t rebuilds = 0;         ///< neighbour rebuilds (diagnostic; never changes results)

    /// A step has ended with `new_exits` particles counted out of the orifice in it.
    HOPPER_HD void end_step(int64_t new_exits) {
        ++step;
        if (new_exits > 0) {
            exits += new_exits;
            last_exit_step = step;
        }
    }
};

/// The stage machine's own state: with the particles and contact rows it is all a checkpoint
/// needs. Plain data, so a CUDA backend keeps one per replica on the device.
struct StageState {
    Stage stage = Stage::Pour;
    StepCounters counters;
    int64_t inserted = 0;          ///< particles poured so far
    int64_t pour_end_step = -1;
    int64_t open_step = -1;
    int64_t exits_at_open = 0;
    bool baffle_closed = true;
    bool settled = false;
    EndReason reason = EndReason::None;
    int64_t rest_step = -1;        ///< first check at which the early clog rule held
    int64_t rest_exits = -1;       ///< exits since opening then
};

/// The scene's stage rules (docs/model.md §7), derived once.
struct StageRules {
    Real dt = 0;
    bool run_settle = true;
    bool run_discharge = true;
    Real pour_clear_height = 0;      ///< the next layer enters once every centre is below this
    Real settle_kinetic_energy = 0;  ///< per particle [J]
    Real settle_max_time = 0;
    Real open_at = 0;                ///< fixed opening, time since the pour began [s] (0: off)
    Real clog_window = 0;
    Real clog_speed = 0;
    Real rest_window = 0;      ///< the early clog rule: no exit for this long ...
    Real rest_speed = 0;       ///< ... and everything near the orifice slower (0: off)
    bool stop_at_rest = true;  ///< end at the early rule (false: record it, wait clog_window)
    Real discharge_time_limit = 0;
    Real energy_unit = 0;            ///< of Observation::kinetic_energy [J]
};

/// The baffle opens at the current step: the stage state of the discharge (stage_update's
/// decision, and the opening of a shared pack, sim/shared_packs.hpp).
HOPPER_HD inline void open_baffle_stage(StageState& s) {
    s.baffle_closed = false;
    s.open_step = s.counters.step;
    s.exits_at_open = s.counters.exits;
    s.stage = Stage::Discharge;
}

/// The stage state of a fresh replica at its opening, from that of a shared pack at the end of
/// its settling (the pack scene ends there with StagesDone): what stage_update leaves.
HOPPER_HD inline StageState open_pack(const StageState& settled) {
    StageState s = settled;
    s.reason = EndReason::None;
    open_baffle_stage(s);
    return s;
}

/// What the caller must do after a stage update.
struct StageDecision {
    bool insert_layer = false;  ///< append the next pour layer
    bool open_baffle = false;   ///< remove the baffle (drop its histories)
};

/// One check of the stage machine, from totals over the whole replica (all ranks): pour
/// (insert the next layer when the plane is clear) -> settle (kinetic energy per particle below
/// the threshold, or the time limit; or, with open_at, a fixed time since the pour began) -> discharge until the first clog (no exit for clog_window
/// and everything near the orifice slower than clog_speed; or, earlier, no exit for rest_window
/// and everything there slower than rest_speed), the funnel empties, or the time limit. `layers_left` counts the pour layers not yet inserted. The CPU stage machine and the
/// CUDA backend's device-side one both call this, so they take the same decisions.
HOPPER_HD inline StageDecision stage_update(const StageRules& r, StageState& s,
                                            const Observation& o, int64_t layers_left) {
    StageDecision d;
    const int64_t step = s.counters.step;
    auto finish = [&](EndReason reason) {
        s.reason = reason;
        s.stage = Stage::Done;
    };
    auto open = [&] {
        d.open_baffle = true;
        open_baffle_stage(s);
    };
    switch (s.stage) {
        case Stage::Pour:
            if (layers_left > 0) {
                if (o.max_height > r.pour_clear_height) break;  // previous layer still in the way
                d.insert_layer = true;
                if (layers_left > 1) break;
            }
            s.pour_end_step = step;
            if (r.run_settle) s.stage = Stage::Settle;
            else if (r.run_discharge) open();
            else finish(EndReason::StagesDone);
            break;
        case Stage::Settle: {
            const Real energy = static_cast<Real>(o.kinetic_energy) * r.energy_unit;
            const bool calm = o.active > 0 && energy / o.active < r.settle_kinetic_energy;
            // a fixed pile-formation time (the original study's protocol) replaces both rules
            const bool due = r.open_at > 0 ? step * r.dt >= r.open_at
                                           : calm || (step - s.pour_end_step) * r.dt >= r.settle_max_time;
            if (!due) break;
            s.settled = calm;
            if (r.run_discharge) open();
            else finish(EndReason::StagesDone);
            break;
        }
        case Stage::Discharge: {
            if (o.in_funnel == 0) {
                finish(EndReason::Emptied);
                break;
            }
            const int64_t last = s.counters.last_exit_step;
            const int64_t quiet_since = last > s.open_step ? last : s.open_step;
            // the early rule: once no grain has left for rest_window and the clog region is
            // at rest, the clog is certain (docs/model.md §7); its first verdict is recorded
            const bool rested = (step - quiet_since) * r.dt >= r.rest_window &&
                                o.max_speed_near_orifice < r.rest_speed;
            if (rested && s.rest_step < 0) {
                s.rest_step = step;
                s.rest_exits = s.counters.exits - s.exits_at_open;
                if (r.stop_at_rest) {
                    finish(EndReason::Clogged);
                    break;
                }
            }
            const bool silent = (step - quiet_since) * r.dt >= r.clog_window;
            if (silent && o.max_speed_near_orifice < r.clog_speed) {
                finish(EndReason::Clogged);
                break;
            }
            if ((step - s.open_step) * r.dt >= r.discharge_time_limit) finish(EndReason::TimeLimit);
            break;
        }
        case Stage::Done: break;
    }
    return d;
}

}  // namespace hopper
