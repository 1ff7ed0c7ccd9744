// Whole replicas: stage order and result sanity, bitwise determinism (repeat, threads,
// neighbour skin) and bit-for-bit restart from a checkpoint.
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <omp.h>

#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"
#include "sim/replica_cost.hpp"
#include "sim/replica_run.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

SceneDesc tiny() { return load_scene(HOPPER_SOURCE_DIR "/input/test_tiny_hopper.yaml"); }

struct Finished {
    ReplicaResult result;
    SimState state;
};

Finished run_replica(const SceneDesc& s, const RunHooks& hooks = {}) {
    ReplicaRun run(s, make_cpu_backend(derive_features(s), make_sim_params(s)));
    Finished f;
    f.result = run.run(hooks);
    run.backend().store(f.state);
    return f;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_identical(const Finished& a, const Finished& b) {
    EXPECT_EQ(a.result.avalanche_size, b.result.avalanche_size);
    EXPECT_EQ(a.result.steps, b.result.steps);
    EXPECT_EQ(a.result.reason, b.result.reason);
    EXPECT_EQ(std::memcmp(&a.result.clog_time, &b.result.clog_time, sizeof(Real)), 0);
    EXPECT_EQ(a.result.pour_time, b.result.pour_time);
    EXPECT_EQ(a.result.settle_time, b.result.settle_time);
    // the particles still in the simulation: one removed below the outlet stays in the store,
    // inactive, until the next neighbour rebuild compacts it away, and the rebuilds' timing
    // is free to differ
    ParticleStore p = a.state.particles, q = b.state.particles;
    p.compact(p.active);
    q.compact(q.active);
    EXPECT_TRUE(same_bits(p.id, q.id));
    EXPECT_TRUE(same_bits(p.position, q.position));
    EXPECT_TRUE(same_bits(p.velocity, q.velocity));
    EXPECT_TRUE(same_bits(p.omega, q.omega));
    EXPECT_TRUE(same_bits(p.wall_history, q.wall_history));
}

}  // namespace

TEST(HopperRun, TinyHopperPoursSettlesOpensAndClogs) {
    const SceneDesc s = tiny();
    const Finished f = run_replica(s);
    const ReplicaResult& r = f.result;
    EXPECT_EQ(r.reason, EndReason::Clogged);  // a 2.4 d orifice clogs long before the limit
    EXPECT_FALSE(r.censored);
    EXPECT_GE(r.avalanche_size, 0);
    EXPECT_LT(r.avalanche_size, s.count);
    EXPECT_EQ(r.particles_remaining, s.count - r.avalanche_size);
    // stages in order, each of positive length, adding up to the steps taken
    EXPECT_GT(r.pour_time, 0);
    EXPECT_GT(r.settle_time, 0);
    EXPECT_TRUE(r.settled);
    EXPECT_GE(r.clog_time, 0);
    EXPECT_GE(r.discharge_time, r.clog_time + s.clog_window);
    EXPECT_NEAR(r.pour_time + r.settle_time + r.discharge_time, r.steps * s.time_step, 1e-12);
    // every particle that left was removed below the outlet; the rest are inside the funnel
    int64_t below = 0;
    for (std::size_t i = 0; i < f.state.particles.size(); ++i)
        if (f.state.particles.position[i].z < 0) ++below;
    EXPECT_EQ(static_cast<int64_t>(f.state.particles.size()) - below, s.count - r.avalanche_size);
}

TEST(HopperRun, FixedOpeningTimeOutlastsTheSettleRules) {
    SceneDesc s = tiny();
    const ReplicaResult ruled = run_replica(s).result;
    // beyond what the kinetic-energy rule and settle.max_time (0.3 s) would allow
    s.settle_open_at = ruled.pour_time + s.settle_max_time + 0.05;
    const ReplicaResult fixed = run_replica(s).result;
    EXPECT_EQ(fixed.pour_time, ruled.pour_time);  // the pour is the same
    const Real opened = fixed.pour_time + fixed.settle_time;
    EXPECT_GE(opened, s.settle_open_at - 1e-12);
    EXPECT_LT(opened, s.settle_open_at + s.check_every * s.time_step + 1e-12);  // at the first check
    EXPECT_TRUE(fixed.settled);  // the pile had calmed by then: the rule held at the opening
}

TEST(HopperRun, CostModelForeseesThePourAndTheSettle) {
    // sim/replica_cost.hpp: the pour from the layers' kinematics, the settle from the last
    // layer's fall plus the pile's relaxation, against the replica itself
    const SceneDesc s = tiny();
    StageCost flow;
    const std::vector<StageCost> expected = expected_stages(s, flow);
    const ReplicaResult r = run_replica(s).result;
    ASSERT_EQ(expected.size(), 3u);
    EXPECT_NEAR(expected[0].seconds, r.pour_time, 0.05 * r.pour_time) << "the pour: kinematics, within 5 %";
    EXPECT_NEAR(expected[1].seconds, r.settle_time, 0.5 * r.settle_time) << "the settle, within 50 %";
    EXPECT_EQ(flow.seconds, s.discharge_time_limit);
}

TEST(HopperRun, SameSeedTwiceIsBitwiseIdentical) {
    const SceneDesc s = tiny();
    expect_identical(run_replica(s), run_replica(s));
    SceneDesc other = s;
    other.seed = s.seed + 1;
    EXPECT_FALSE(same_bits(run_replica(other).state.particles.position, run_replica(s).state.particles.position));
}

TEST(HopperRun, ThreadCountDoesNotChangeABit) {
    const SceneDesc s = tiny();
    omp_set_num_threads(1);
    const Finished one = run_replica(s);
    omp_set_num_threads(2);
    const Finished two = run_replica(s);
    expect_identical(one, two);
}

TEST(HopperRun, NeighbourSkinAndRebuildTimingDoNotChangeABit) {
    // docs/architecture.md: a rebuild changes only which non-touching pairs are listed
    SceneDesc s = tiny();
    const Finished a = run_replica(s);
    s.neighbor_skin = 0.3 * s.diameter;
    const Finished b = run_replica(s);
    expect_identical(a, b);
}

TEST(HopperRun, RestartFromCheckpointEqualsTheUninterruptedRun) {
    const SceneDesc s = tiny();
    const std::string path =
        (std::filesystem::temp_directory_path() / "hopper_restart_test.checkpoint.h5").string();
    // checkpoints in the settle stage and in the discharge stage
    for (const Stage wanted : {Stage::Settle, Stage::Discharge}) {
        bool written = false;
        RunHooks hooks;
        hooks.on_checkpoint = [&](const StageState& st, const Backend& b) {
            if (written || st.stage != wanted) return;
            if (wanted == Stage::Discharge && st.counters.exits < 3) return;
            SimState state;
            b.store(state);
            write_checkpoint(path, s, st, state);
            written = true;
        };
        const Finished full = run_replica(s, hooks);
        ASSERT_TRUE(written);
        const Checkpoint ck = read_checkpoint(path, s);
        ASSERT_EQ(ck.stage.stage, wanted);
        ReplicaRun resumed(s, make_cpu_backend(derive_features(s), make_sim_params(s)));
        resumed.restore(ck.stage, ck.state);
        // restoring an opened run keeps every wall spring (no second opening drops them)
        SimState back;
        resumed.backend().store(back);
        EXPECT_TRUE(same_bits(back.particles.wall_history, ck.state.particles.wall_history));
        Finished again;
        again.result = resumed.run();
        resumed.backend().store(again.state);
        expect_identical(full, again);
    }
    std::filesystem::remove(path);
}

// Restoring a run whose baffle is already open does not open it a second time: the grains
// over the orifice keep their springs (here those of a settled pile's baffle contacts, which a
// second opening would clear).
TEST(HopperRun, RestoringAnOpenedRunKeepsEverySpring) {
    const SceneDesc s = test::lattice_pile();
    test::Engine settle(s);
    settle.advance(30000);
    const SimState pile = settle.state();
    const FunnelGeometry g = settle.params.funnel;
    int springs_over_orifice = 0;
    for (std::size_t i = 0; i < pile.particles.size(); ++i)
        springs_over_orifice += over_orifice(g, pile.particles.position[i]) &&
                                norm(pile.particles.wall_history[i * kWallSlots + kWallBottom]) > 0;
    ASSERT_GT(springs_over_orifice, 0);
    StageState opened;
    opened.stage = Stage::Discharge;
    opened.counters.step = 30000;
    opened.pour_end_step = opened.open_step = 30000;
    opened.baffle_closed = false;
    ReplicaRun run(s, make_cpu_backend(derive_features(s), make_sim_params(s)));
    run.restore(opened, pile);
    SimState back;
    run.backend().store(back);
    EXPECT_TRUE(same_bits(back.particles.wall_history, pile.particles.wall_history));
}

// A snapshot read back through pour.mode file continues as the run it came from (a restart of
// it): 48 spinning spheres in free fall, snapshot after 2,000 steps, then 40,000 steps more of
// landing and bouncing in both (positions equal to 1e-12).
TEST(HopperRun, SnapshotReloadedAsAFileContinuesTheRun) {
    std::string given = test::study_particles_yaml(0.8) + "funnel:\n  diameter: 20 d\n  orifice_diameter: 3 d\n"
                        "gravity: 9.81\ntime_step: 5.0e-7\nstages: [pour]\npour:\n  mode: given\n  particles:\n";
    for (int k = 0; k < 48; ++k)
        given += fmt::format("    - {{position: [{} d, {} d, {} d], velocity: [{}, {}, -0.1], angular_velocity: [{}, {}, {}]}}\n",
                             -6 + 2.4 * (k % 6), -3 + 2.4 * ((k / 6) % 3), 1.2 + 1.6 * (k / 18), 0.05 * (k % 3) - 0.05,
                             0.03 * (k % 5) - 0.06, k % 7 - 3.0, 2.0 - k % 4, 0.5 * k);
    const SceneDesc a_scene = test::scene(given);
    test::Engine a(a_scene);
    a.advance(2000);
    const std::string path = (std::filesystem::temp_directory_path() / "hopper_reload_snapshot.h5").string();
    std::filesystem::remove(path);
    {
        ResultsFile file(path, a_scene, derive_features(a_scene));
        SnapshotWriter(file).write(a.state().particles, 2000, 2000 * 5e-7);  // a temporary, written at once
    }
    const SimState at_snapshot = a.state();
    for (const Vec3& h : at_snapshot.rows.history) ASSERT_EQ(norm(h), 0) << "a contact before the snapshot";
    for (const Vec3& h : at_snapshot.particles.wall_history) ASSERT_EQ(norm(h), 0) << "a wall contact before it";
    a.advance(40000);
    std::string from_file = given.substr(0, given.find("  mode: given")) + "  mode: file\n  file: " + path + "\n";
    test::Engine b(test::scene(from_file));
    b.advance(40000);
    const SimState sa = a.state(), sb = b.state();
    const ParticleStore &p = sa.particles, &q = sb.particles;
    ASSERT_EQ(p.size(), q.size());
    int bounced = 0;  // landed and thrown back up by the floor or a neighbour
    for (std::size_t i = 0; i < p.size(); ++i) bounced += p.velocity[i].z > 0;
    EXPECT_GT(bounced, 10) << "the continuation had no collisions";
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, norm(p.position[i] - q.position[i]) / norm(p.position[i]));
    EXPECT_LE(worst, 1e-12);
    std::filesystem::remove(path);
}

TEST(HopperRun, CheckpointOfAnotherSceneIsRefused) {
    const SceneDesc s = tiny();
    const std::string path =
        (std::filesystem::temp_directory_path() / "hopper_refuse_test.checkpoint.h5").string();
    SimState state;
    write_checkpoint(path, s, StageState{}, state);
    SceneDesc other = parse_scene(s.text + "\n# changed\n", "other.yaml");
    EXPECT_THROW(read_checkpoint(path, other), RunError);
    std::filesystem::remove(path);
}

TEST(HopperRun, WatchdogStopsANanOrRunawayStateWithADiagnostic) {
    const SceneDesc s = tiny();
    for (const bool nan : {true, false}) {
        ReplicaRun run(s, make_cpu_backend(derive_features(s), make_sim_params(s)));
        SimState state;
        run.backend().store(state);
        ASSERT_GT(state.particles.size(), 3u);
        state.particles.velocity[3] = nan ? Vec3{NAN, 0, 0} : Vec3{1e3, 0, 0};
        run.restore(run.stage(), state);
        try {
            run.run();
            FAIL() << "an unstable state ran on (nan = " << nan << ")";
        } catch (const UnstableRun& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find("went unstable at step"), std::string::npos) << msg;
            EXPECT_NE(msg.find("particle 3 at"), std::string::npos) << msg;
            EXPECT_NE(msg.find(nan ? "1 particle(s) with NaN" : "against the limit"), std::string::npos) << msg;
        }
    }
}

TEST(HopperRun, ConicalHopperHoldsItsPileAndDischarges) {
    // the tiny hopper with a 45 degree cone: the pile rests on the cone (no particle deeper
    // than 1 % of its radius into a wall) and the run ends in a clog or an empty funnel
    std::string text = tiny().text;
    const std::string orifice = "  orifice_diameter: 2.4 d";
    text.replace(text.find(orifice), orifice.size(), orifice + "\n  cone_angle: 45");
    const SceneDesc cone = parse_scene(text, "cone.yaml");
    ASSERT_TRUE(derive_features(cone).cone);
    SceneDesc settle_only = cone;
    settle_only.run_discharge = false;
    const Finished pile = run_replica(settle_only);
    EXPECT_EQ(pile.result.reason, EndReason::StagesDone);
    const FunnelGeometry g = make_sim_params(cone).funnel;
    const ParticleStore& p = pile.state.particles;
    ASSERT_EQ(static_cast<int64_t>(p.size()), cone.count);
    int on_cone = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Real r = p.radius[i];
        for (const WallContact& c : {cylinder_contact(g, p.position[i], r), bottom_contact<true>(g, p.position[i], r, true),
                                     baffle_contact<true>(g, p.position[i], r, true)})
            if (c.touching) {
                EXPECT_GT(c.distance, 0.99 * r) << "particle " << p.id[i];
            }
        if (cone_contact(g, p.position[i], r).touching) ++on_cone;
        const Real rho = std::hypot(p.position[i].x, p.position[i].y);
        if (p.position[i].z < g.cone_top_z) {  // inside the cone's radius at that height
            EXPECT_LT(rho, g.orifice_radius + p.position[i].z / std::tan(M_PI / 4) + 1e-9);
        }
    }
    EXPECT_GT(on_cone, 10);
    const Finished full = run_replica(cone);
    EXPECT_TRUE(full.result.reason == EndReason::Clogged || full.result.reason == EndReason::Emptied);
    EXPECT_GE(full.result.avalanche_size, 0);
}
