// The discharge stage's end rules (sim/stage_machine.hpp, docs/model.md §7) on made-up
// observations: the full clog window, the early rule once the clog region is at rest, its
// recorded verdict when it does not stop the run, and the time limit.
#include <gtest/gtest.h>

#include "sim/stage_machine.hpp"
#include "sim/stage_profile.hpp"

using namespace hopper;

namespace {

constexpr Real kDt = 1e-3;  // one step per millisecond: times read as step counts

StageRules rules(bool stop_at_rest) {
    StageRules r;
    r.dt = kDt;
    r.clog_window = 0.3;
    r.clog_speed = 5e-3;
    r.rest_window = 0.05;
    r.rest_speed = 5e-4;
    r.stop_at_rest = stop_at_rest;
    r.discharge_time_limit = 5.0;
    return r;
}

/// A replica opened at step 0 with `exits` out, the last at step `last_exit`.
StageState discharging(int64_t exits, int64_t last_exit) {
    StageState s;
    s.stage = Stage::Discharge;
    s.baffle_closed = false;
    s.open_step = 0;
    s.counters.exits = exits;
    s.counters.last_exit_step = last_exit;
    return s;
}

/// Runs checks every 10 steps from `from` to `to` with the clog region's largest speed
/// speed(step); returns the step at which the replica ended, or -1.
template <class Speed>
int64_t run_checks(const StageRules& r, StageState& s, int64_t from, int64_t to, Speed speed) {
    for (int64_t step = from; step <= to; step += 10) {
        s.counters.step = step;
        Observation o;
        o.active = o.in_funnel = 100;
        o.max_speed_near_orifice = speed(step);
        stage_update(r, s, o, 0);
        if (s.stage == Stage::Done) return step;
    }
    return -1;
}

}  // namespace

TEST(StageMachine, EarlyRuleEndsTheRunOnceTheRegionIsAtRest) {
    StageState s = discharging(40, 1000);
    // the region slows down: 2 mm/s until step 1100, then 0.1 mm/s
    const int64_t end = run_checks(rules(true), s, 1000, 2000, [](int64_t step) { return step < 1100 ? 2e-3 : 1e-4; });
    EXPECT_EQ(end, 1100);  // 100 ms after the last exit: silent for 50 ms and at rest
    EXPECT_EQ(s.reason, EndReason::Clogged);
    EXPECT_EQ(s.rest_step, 1100);
    EXPECT_EQ(s.rest_exits, 40);
}

TEST(StageMachine, EarlyRuleNeedsItsSilentWindow) {
    StageState s = discharging(40, 1000);
    const int64_t end = run_checks(rules(true), s, 1000, 2000, [](int64_t) { return 1e-4; });
    EXPECT_EQ(end, 1050);  // at rest at once, but no sooner than rest_window after the exit
}

TEST(StageMachine, WithoutRestTheFullWindowDecides) {
    StageState s = discharging(40, 1000);
    // 1 mm/s: below clog_speed, never below rest_speed
    const int64_t end = run_checks(rules(true), s, 1000, 2000, [](int64_t) { return 1e-3; });
    EXPECT_EQ(end, 1300);
    EXPECT_EQ(s.reason, EndReason::Clogged);
    EXPECT_EQ(s.rest_step, -1);
}

TEST(StageMachine, RecordedVerdictLetsTheFullWindowEndTheRun) {
    StageState s = discharging(40, 1000);
    const int64_t end = run_checks(rules(false), s, 1000, 2000, [](int64_t) { return 1e-4; });
    EXPECT_EQ(end, 1300);
    EXPECT_EQ(s.rest_step, 1050);
    EXPECT_EQ(s.rest_exits, 40);
    // a verdict that a later exit proves wrong stays recorded as it was
    StageState t = discharging(40, 1000);
    run_checks(rules(false), t, 1000, 1200, [](int64_t) { return 1e-4; });
    t.counters.exits = 45;
    t.counters.last_exit_step = 1200;
    run_checks(rules(false), t, 1210, 2000, [](int64_t) { return 1e-4; });
    EXPECT_EQ(t.reason, EndReason::Clogged);
    EXPECT_EQ(t.rest_exits, 40);
    EXPECT_EQ(t.counters.exits - t.exits_at_open, 45);
}

TEST(StageMachine, RestSpeedZeroTurnsTheEarlyRuleOff) {
    StageRules r = rules(true);
    r.rest_speed = 0;
    StageState s = discharging(40, 1000);
    EXPECT_EQ(run_checks(r, s, 1000, 2000, [](int64_t) { return 0.0; }), 1300);
    EXPECT_EQ(s.rest_step, -1);
}

TEST(StageMachine, TimeLimitCensorsAFlowThatNeverRests) {
    StageState s = discharging(40, 1000);
    StageRules r = rules(true);
    r.discharge_time_limit = 1.5;
    EXPECT_EQ(run_checks(r, s, 1000, 2000, [](int64_t) { return 0.05; }), 1500);
    EXPECT_EQ(s.reason, EndReason::TimeLimit);
}

namespace {

/// A settling replica whose pour ended at step 200; checks every 10 steps from step 200 with the
/// pile's kinetic energy per particle energy(step) [units of 1 J]; returns the opening step or -1.
template <class Energy>
int64_t opening_step(const StageRules& r, StageState& s, Energy energy) {
    s.stage = Stage::Settle;
    s.pour_end_step = 200;
    for (int64_t step = 200; step <= 5000; step += 10) {
        s.counters.step = step;
        Observation o;
        o.active = o.in_funnel = 100;
        o.kinetic_energy = energy(step) * o.active;
        stage_update(r, s, o, 0);
        if (s.stage == Stage::Discharge) return step;
    }
    return -1;
}

StageRules settle_rules(Real open_at) {
    StageRules r = rules(true);
    r.energy_unit = 1;
    r.settle_kinetic_energy = 5;  // calm below 5 J per particle
    r.settle_max_time = 1.0;
    r.open_at = open_at;
    return r;
}

}  // namespace

TEST(StageMachine, SettleOpensOnceThePileIsCalmOrAtItsTimeLimit) {
    StageState calm;
    EXPECT_EQ(opening_step(settle_rules(0), calm, [](int64_t step) { return step < 700 ? 10 : 1; }), 700);
    EXPECT_TRUE(calm.settled);
    StageState restless;
    EXPECT_EQ(opening_step(settle_rules(0), restless, [](int64_t) { return 10; }), 1200);  // 1 s after the pour
    EXPECT_FALSE(restless.settled);
}

TEST(StageMachine, FixedOpeningTimeReplacesTheSettleRules) {
    // 2 s after the pour began (step 0), whether the pile calmed long before or never did
    StageState calm;
    EXPECT_EQ(opening_step(settle_rules(2.0), calm, [](int64_t step) { return step < 700 ? 10 : 1; }), 2000);
    EXPECT_TRUE(calm.settled);  // the row still says whether the kinetic-energy rule held
    EXPECT_EQ(calm.open_step, 2000);
    StageState restless;
    EXPECT_EQ(opening_step(settle_rules(2.0), restless, [](int64_t) { return 10; }), 2000);
    EXPECT_FALSE(restless.settled);
    // a pour that outlasts the fixed time opens at the first settle check
    StageState late;
    EXPECT_EQ(opening_step(settle_rules(0.1), late, [](int64_t) { return 10; }), 200);
}

// The profile's clog window (sim/stage_profile.hpp): the discharge intervals after the last
// exit, split off when the run clogs, folded back when it ends otherwise.
TEST(StageProfiler, TheClogWindowIsTheQuietEndOfAClog) {
    auto run = [](EndReason reason) {
        StageProfiler p;
        StepCounters c;
        auto interval = [&](Stage stage, int64_t steps, bool exit) {
            p.begin(stage, c, 0, 0);
            c.step += steps;
            if (exit) c.last_exit_step = c.step;
            p.end(c, 0, 0, 1e-3 * steps, 0);
        };
        interval(Stage::Pour, 100, false);
        interval(Stage::Discharge, 100, true);
        interval(Stage::Discharge, 100, false);  // quiet, then an exit: still the flow
        interval(Stage::Discharge, 100, true);
        interval(Stage::Discharge, 100, false);  // quiet to the end
        interval(Stage::Discharge, 100, false);
        p.finish(reason);
        return p.stages();
    };
    const std::vector<StageProfile> clogged = run(EndReason::Clogged);
    ASSERT_EQ(clogged.size(), 3u);
    EXPECT_EQ(clogged[1].steps, 300);
    EXPECT_FALSE(clogged[1].clog_window);
    EXPECT_EQ(clogged[2].steps, 200);
    EXPECT_TRUE(clogged[2].clog_window);
    EXPECT_DOUBLE_EQ(clogged[2].wall, 0.2);
    const std::vector<StageProfile> censored = run(EndReason::TimeLimit);
    ASSERT_EQ(censored.size(), 2u);
    EXPECT_EQ(censored[1].steps, 500);
}
