// One test body for every backend (README.md "Tests"): each test runs on the CPU backend and,
// in a CUDA build, on the CUDA backend, and compares with the CPU reference.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <string>

#include "backend_fixture.hpp"
#include "backends/backend_factory.hpp"
#include "io/pool_image_file.hpp"
#include "physics/particle_forces.hpp"
#include "scene/rough_floor.hpp"
#include "sim/replica_run.hpp"
#include "study/study.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

class BackendTest : public test::PerBackend {};

/// A small clogging hopper (the e2e tests' tiny scene).
SceneDesc tiny_hopper() { return load_scene(HOPPER_SOURCE_DIR "/input/test_tiny_hopper.yaml"); }

double max_relative_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        worst = std::max(worst, norm(a[i] - b[i]) / std::max(norm(b[i]), 1e-300));
    return worst;
}

/// Runs `steps` steps, opening the baffle halfway, and returns the state.
SimState short_run(const SceneDesc& s, BackendKind kind, int64_t steps) {
    test::Engine e(s, true, kind);
    e.advance(steps / 2);
    e.backend->set_baffle(false);
    e.advance(steps - steps / 2);
    return e.state();
}

/// Steps of the short comparison run (HOPPER_TEST_STEPS shortens it under compute-sanitizer).
int64_t short_steps() {
    const char* v = std::getenv("HOPPER_TEST_STEPS");
    return v ? std::atoll(v) : 20000;
}

TEST_P(BackendTest, ShortRunAgreesWithCpuReference) {
    const SceneDesc s = test::lattice_pile();
    const int64_t steps = short_steps();
    const SimState ref = short_run(s, BackendKind::Cpu, steps);
    const SimState got = short_run(s, kind(), steps);
    ASSERT_EQ(got.particles.size(), ref.particles.size());
    EXPECT_EQ(got.particles.id, ref.particles.id);
    // after the full run the pile is in contact with walls and neighbours: the test exercises
    // every force path (a shortened run, for compute-sanitizer, stops before that)
    std::size_t touching = 0;
    for (std::size_t k = 0; k < ref.rows.history.size(); ++k) touching += norm2(ref.rows.history[k]) > 0;
    if (steps >= 20000) {
        EXPECT_GT(touching, ref.particles.size());
    }
    // both builds round alike (no contraction into FMA on either side): 1e-12 relative
    const double dx = max_relative_difference(got.particles.position, ref.particles.position);
    const double dv = max_relative_difference(got.particles.velocity, ref.particles.velocity);
    EXPECT_LE(dx, 1e-12) << "positions";
    EXPECT_LE(dv, 1e-9) << "velocities";
    RecordProperty("max_relative_position_difference", std::to_string(dx));
    std::printf("%s vs cpu after %lld steps: positions %.3e, velocities %.3e (max relative)\n",
                backend_name(kind()), static_cast<long long>(steps), dx, dv);
}

// The same run on a rough floor (funnel.floor: rough): the glued spheres take part in the
// grains' contacts with infinite mass and never move, on every backend alike.
TEST_P(BackendTest, RoughFloorPileAgreesWithCpuReference) {
    const SceneDesc s = test::lattice_pile("  floor: rough\n");
    const int64_t steps = short_steps();
    const SimState ref = short_run(s, BackendKind::Cpu, steps);
    const SimState got = short_run(s, kind(), steps);
    ASSERT_EQ(got.particles.size(), ref.particles.size());
    EXPECT_EQ(got.particles.id, ref.particles.id);
    EXPECT_EQ(got.particles.active, ref.particles.active);
    const std::vector<Vec3> sites = rough_floor_sites(s);
    ASSERT_GT(sites.size(), 20u);
    std::size_t touching_floor = 0;  // grains resting on glued spheres
    for (std::size_t i = 0; i < got.particles.size(); ++i) {
        if (got.particles.id[i] >= static_cast<int64_t>(sites.size())) break;
        EXPECT_EQ(got.particles.active[i], kFixedParticle);
        EXPECT_EQ(0, std::memcmp(&got.particles.position[i], &sites[got.particles.id[i]], sizeof(Vec3)));
    }
    for (std::size_t i = 0; i < ref.particles.size(); ++i)
        for (int64_t k = ref.rows.row_start[i]; k < ref.rows.row_start[i + 1]; ++k)
            touching_floor += ref.particles.active[i] == kMovingParticle &&
                              ref.rows.partner_id[k] < static_cast<int64_t>(sites.size()) &&
                              norm(ref.particles.position[i] - sites[ref.rows.partner_id[k]]) < 1e-3;
    if (steps >= 20000) {
        EXPECT_GT(touching_floor, 20u);
    }
    const double dx = max_relative_difference(got.particles.position, ref.particles.position);
    EXPECT_LE(dx, 1e-12) << "positions";
    std::printf("%s vs cpu on the rough floor after %lld steps: positions %.3e (max relative), %zu grain-floor contacts\n",
                backend_name(kind()), static_cast<long long>(steps), dx, touching_floor);
}

// Opening the baffle of a settled pile clears the histories of the baffle's contacts and no
// others (walls.hpp baffle_history_slot): on a flat bottom the floor springs of the grains over
// the orifice, on a cone the disc's slot; every other wall spring is kept bit for bit.
TEST_P(BackendTest, OpeningClearsOnlyTheBafflesContacts) {
    for (const std::string cone : {"", "  cone_angle: 30\n"}) {
        SCOPED_TRACE(cone.empty() ? "flat bottom" : "30 degree cone");
        const SceneDesc s = test::lattice_pile(cone);
        test::Engine e(s, true, kind());
        e.advance(30000);
        const SimState before = e.state();
        e.backend->set_baffle(false);
        const SimState after = e.state();
        const ParticleStore &p = before.particles, &q = after.particles;
        ASSERT_EQ(p.id, q.id);
        const FunnelGeometry& g = e.params.funnel;
        int cleared = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const int drop = cone.empty() ? baffle_history_slot<false>(g, p.position[i])
                                          : baffle_history_slot<true>(g, p.position[i]);
            for (int slot = 0; slot < kWallSlots; ++slot) {
                const Vec3 h0 = p.wall_history[i * kWallSlots + slot], h1 = q.wall_history[i * kWallSlots + slot];
                if (slot == drop) {
                    EXPECT_EQ(norm(h1), 0) << "particle " << p.id[i];
                    cleared += norm(h0) > 0;
                } else {
                    EXPECT_EQ(0, std::memcmp(&h0, &h1, sizeof(Vec3))) << "particle " << p.id[i] << " slot " << slot;
                }
            }
        }
        EXPECT_GT(cleared, 0) << "no baffle contact carried a spring";
    }
}

TEST_P(BackendTest, StoredStateContinuesBitForBit) {
    const SceneDesc s = test::lattice_pile();
    test::Engine whole(s, true, kind());
    whole.advance(8000);
    test::Engine first(s, true, kind());
    first.advance(4000);
    const SimState mid = first.state();
    auto second = make_backend(kind(), derive_features(s), make_sim_params(s));
    second->load(mid);
    StepCounters c = first.counters;
    second->advance(4000, c);
    SimState resumed;
    second->store(resumed);
    const SimState ref = whole.state();
    ASSERT_EQ(resumed.particles.size(), ref.particles.size());
    EXPECT_EQ(0, std::memcmp(resumed.particles.position.data(), ref.particles.position.data(),
                             ref.particles.position.size() * sizeof(Vec3)));
    EXPECT_EQ(0, std::memcmp(resumed.particles.velocity.data(), ref.particles.velocity.data(),
                             ref.particles.velocity.size() * sizeof(Vec3)));
    EXPECT_EQ(0, std::memcmp(resumed.particles.omega.data(), ref.particles.omega.data(),
                             ref.particles.omega.size() * sizeof(Vec3)));
    EXPECT_EQ(c.step, whole.counters.step);
}

ReplicaResult cpu_row(const SceneDesc& s, uint32_t replica) {
    ReplicaRun run(s, make_cpu_backend(derive_features(s), make_sim_params(s)), replica);
    return run.run();
}

TEST_P(BackendTest, HopperReplicaGivesTheCpuRow) {
    const SceneDesc s = tiny_hopper();
    ReplicaRun run(s, make_backend(kind(), derive_features(s), make_sim_params(s)));
    const ReplicaResult r = run.run();
    EXPECT_EQ(r.reason, EndReason::Clogged);
    EXPECT_GT(r.avalanche_size, 0);
    EXPECT_LT(r.avalanche_size, s.count);
    if (kind() != BackendKind::Cpu) test::expect_same_row(r, cpu_row(s, 0));
}

TEST_P(BackendTest, PoolRowsDependOnlyOnTheReplica) {
    const SceneDesc s = tiny_hopper();
    std::vector<ReplicaJob> jobs;
    for (uint32_t r = 0; r < 3; ++r) jobs.push_back({&s, r});
    std::map<uint32_t, ReplicaResult> rows;
    auto pool = make_replica_pool(kind(), s, 2);  // three replicas through two slots: a refill
    pool->run(jobs, [&](const ReplicaJob& j, const ReplicaResult& r) {
        EXPECT_EQ(r.replica, j.replica);
        EXPECT_TRUE(rows.emplace(j.replica, r).second) << "replica " << j.replica << " twice";
    });
    ASSERT_EQ(rows.size(), jobs.size());
    for (const auto& [replica, row] : rows) {
        EXPECT_NE(row.reason, EndReason::None);
        EXPECT_GE(row.avalanche_size, 0);
    }
    // the same seeds in a single slot, and on the CPU one by one, give the same rows
    if (kind() == BackendKind::Cpu) return;  // the CPU pool is the one-by-one reference
    auto single = make_replica_pool(kind(), s, 1);
    single->run({jobs[2]}, [&](const ReplicaJob&, const ReplicaResult& r) { test::expect_same_row(r, rows[2]); });
    for (uint32_t r = 0; r < 2; ++r) test::expect_same_row(rows[r], cpu_row(s, r));
}

// An orifice sweep on a flat bottom pours and settles each replica once and opens that pack at
// every orifice (sim/shared_packs.hpp): its rows are those of fresh pours, bit for bit, with
// half the pours. The configurations come from a study file, which finds the shared pack.
TEST_P(BackendTest, SharedPackGivesTheRowsOfFreshPours) {
    std::string text = test::read_file(HOPPER_SOURCE_DIR "/input/test_tiny_hopper.yaml");
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"  height: 16 d", "  mode: lattice\n  height: 16 d"}, {"max_time: 0.3", "max_time: 0.02"},
             {"time_limit: 1.0", "time_limit: 0.1"}, {"clog_window: 0.1", "clog_window: 0.02\n  rest_window: 0.01"}})
        text.replace(text.find(from), from.size(), to);
    const std::string dir = ::testing::TempDir();
    test::write_file(dir + "/shared_pack_scene.yaml", text);
    const StudyDesc st = parse_study("scene: shared_pack_scene.yaml\nreplicas: 2\nsweep:\n"
                                     "  funnel.orifice_diameter: [2.4 d, 2.6 d]\n",
                                     dir + "/shared_pack.yaml");
    ASSERT_EQ(st.configurations.size(), 2u);
    ASSERT_FALSE(st.configurations[0].pack_key.empty());
    ASSERT_EQ(st.configurations[0].pack_key, st.configurations[1].pack_key);
    std::vector<ReplicaJob> fresh, shared;
    for (uint32_t r = 0; r < 2; ++r)
        for (const StudyConfiguration& c : st.configurations) {
            fresh.push_back({&c.scene, r, c.index});
            shared.push_back({&c.scene, r, c.index, &st.configurations[0].pack_scene, 0});
        }
    auto run = [&](const std::vector<ReplicaJob>& jobs, int64_t& pours) {
        std::map<std::pair<int, uint32_t>, ReplicaResult> rows;
        auto pool = make_replica_pool(kind(), st.configurations[0].scene, 2);
        pool->run(jobs, [&](const ReplicaJob& j, const ReplicaResult& r) { rows[{j.configuration, j.replica}] = r; });
        pours = pool->pours();
        return rows;
    };
    int64_t fresh_pours = 0, shared_pours = 0;
    const auto a = run(fresh, fresh_pours), b = run(shared, shared_pours);
    EXPECT_EQ(fresh_pours, 4);
    EXPECT_EQ(shared_pours, 2);
    ASSERT_EQ(a.size(), 4u);
    ASSERT_EQ(b.size(), 4u);
    int discharged = 0;
    for (const auto& [key, row] : a) {
        SCOPED_TRACE(fmt::format("configuration {} replica {}", key.first, key.second));
        test::expect_same_row(b.at(key), row);
        EXPECT_EQ(b.at(key).rest_avalanche_size, row.rest_avalanche_size);
        discharged += row.avalanche_size > 0;
    }
    EXPECT_GT(discharged, 0) << "no grain left: the test opens nothing";
}

// A pool stopped mid-replica hands over an image of its replicas in flight (here through the
// file `hopper study` keeps it in); a new pool continues from it and the rows equal those of an
// uninterrupted run. The host looks at the replicas (polls) in proportion to the steps taken, so
// the two parts together may not poll much more than the uninterrupted run: a pool that ignored
// the image and started its replicas over would.
TEST_P(BackendTest, SuspendedPoolContinuesItsReplicas) {
    const SceneDesc s = tiny_hopper();
    std::vector<ReplicaJob> jobs;
    for (uint32_t r = 0; r < 3; ++r) jobs.push_back({&s, r, 0});
    auto run_pool = [&](const std::vector<ReplicaJob>& todo, const PoolImage* resume,
                        int64_t stop_at_poll, std::map<uint32_t, ReplicaResult>& rows,
                        PoolImage* saved) {
        int64_t polls = 0;
        Suspension suspension;
        suspension.resume = resume;
        suspension.requested = [&] { return ++polls == stop_at_poll; };
        suspension.save = [&](const PoolImage& image) { *saved = image; };
        auto pool = make_replica_pool(kind(), s, 2);
        const bool finished = pool->run(todo, [&](const ReplicaJob& j, const ReplicaResult& r) {
            EXPECT_TRUE(rows.emplace(j.replica, r).second) << "replica " << j.replica << " twice";
        }, &suspension);
        EXPECT_EQ(finished, stop_at_poll < 0 || polls < stop_at_poll);
        return polls;
    };
    std::map<uint32_t, ReplicaResult> reference, rows;
    PoolImage image;
    const int64_t whole = run_pool(jobs, nullptr, -1, reference, nullptr);
    ASSERT_EQ(reference.size(), jobs.size());
    const int64_t stop = whole / 2;
    ASSERT_GT(stop, 4) << "too few polls to stop in the middle";
    const int64_t first = run_pool(jobs, nullptr, stop, rows, &image);
    ASSERT_LT(rows.size(), jobs.size());
    int busy = 0;
    for (const PoolImage::Slot& slot : image.slots) busy += slot.configuration >= 0;
    ASSERT_GT(busy, 0) << "no replica was in flight";

    const std::string path = ::testing::TempDir() + "/suspended_pool_" + backend_name(kind()) + ".h5";
    write_pool_image(path, "test", image);
    std::string why;
    const std::optional<PoolImage> back = read_pool_image(path, "test", why);
    ASSERT_TRUE(back.has_value()) << why;
    EXPECT_FALSE(read_pool_image(path, "another study", why).has_value());
    EXPECT_FALSE(why.empty());

    std::vector<ReplicaJob> left;
    for (const ReplicaJob& j : jobs)
        if (!rows.count(j.replica)) left.push_back(j);
    const int64_t second = run_pool(left, &*back, -1, rows, nullptr);
    ASSERT_EQ(rows.size(), jobs.size());
    for (const auto& [replica, row] : reference) test::expect_same_row(rows.at(replica), row);
    EXPECT_LE(first + second, whole + 2) << "the continued pool did the suspended work again";
}

INSTANTIATE_TEST_SUITE_P(Backends, BackendTest, ::testing::ValuesIn(test::compiled_backends()),
                         test::backend_test_name);

}  // namespace
