// One scene over several ranks (slabs along the funnel axis): the same particles, bit for bit,
// and the same result row as on one rank. Run under mpiexec with 1, 2 and 3 ranks. The GPU
// cases (one GPU per rank; ranks share a GPU when there are fewer) are skipped in a build
// without CUDA; with CUDA and no GPU they fail unless the build has HOPPER_SKIP_GPU_TESTS=ON.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>

#include "backends/backend_factory.hpp"
#include "core/bytes.hpp"
#include "decomposition/decomposed_backend.hpp"
#include "sim/replica_run.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

struct Snapshot {
    int64_t id;
    Vec3 x, v, w;
};

/// Every rank's owned particles, on rank 0, by id.
std::map<int64_t, Snapshot> gather_state(const Comm& comm, const Backend& b) {
    SimState s;
    b.store(s);
    std::vector<Snapshot> mine;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
        mine.push_back({s.particles.id[i], s.particles.position[i], s.particles.velocity[i],
                        s.particles.rotation ? s.particles.omega[i] : Vec3{}});
    std::vector<char> bytes(mine.size() * sizeof(Snapshot));
    if (!bytes.empty()) std::memcpy(bytes.data(), mine.data(), bytes.size());
    const std::vector<char> all = comm.gather(bytes);
    std::map<int64_t, Snapshot> out;
    for (std::size_t k = 0; k + sizeof(Snapshot) <= all.size(); k += sizeof(Snapshot)) {
        Snapshot r;
        std::memcpy(&r, all.data() + k, sizeof r);
        EXPECT_TRUE(out.emplace(r.id, r).second) << "particle " << r.id << " on two ranks";
    }
    return out;
}

/// The lattice pile falls onto the baffle through the slab boundaries and, opened, out of the
/// orifice: on `backend` and on the one-rank CPU backend; positions, velocities and spins
/// must agree bit for bit.
void expect_one_rank_particles(std::unique_ptr<DecomposedBackend> split, const char* what) {
    const Comm& comm = world_comm();
    const SceneDesc s = test::lattice_pile();
    const Features f = derive_features(s);
    auto run = [&](Backend& b) {
        SimState state;
        state.particles.rotation = f.friction;
        Pourer(s, 0).insert(state.particles, -1e300);
        b.load(state);
        StepCounters c;
        b.advance(10000, c);
        b.set_baffle(false);
        b.advance(10000, c);
        return c;
    };
    const StepCounters c_split = run(*split);
    const auto got = gather_state(comm, *split);
    auto whole = make_cpu_backend(f, make_sim_params(s));
    const StepCounters c_whole = run(*whole);
    EXPECT_EQ(c_split.exits, c_whole.exits);
    EXPECT_EQ(c_split.last_exit_step, c_whole.last_exit_step);
    EXPECT_EQ(c_split.rebuilds, c_whole.rebuilds);
    const int64_t rebalances = comm.sum(split->stats().rebalances);
    if (comm.rank() != 0) return;
    SimState ref;
    whole->store(ref);
    std::size_t active = 0;
    for (std::size_t i = 0; i < ref.particles.size(); ++i) {
        if (!ref.particles.active[i]) continue;
        ++active;
        const auto it = got.find(ref.particles.id[i]);
        ASSERT_NE(it, got.end()) << what << ": particle " << ref.particles.id[i] << " lost";
        EXPECT_EQ(0, std::memcmp(&it->second.x, &ref.particles.position[i], sizeof(Vec3))) << what;
        EXPECT_EQ(0, std::memcmp(&it->second.v, &ref.particles.velocity[i], sizeof(Vec3))) << what;
        EXPECT_EQ(0, std::memcmp(&it->second.w, &ref.particles.omega[i], sizeof(Vec3))) << what;
    }
    EXPECT_EQ(got.size(), active);
    EXPECT_GT(c_whole.exits, 0);
    std::printf("%s, %d rank(s): %zu particles identical to one rank after 20000 steps, %lld out, "
                "%lld rebalances\n",
                what, comm.size(), active, static_cast<long long>(c_whole.exits),
                static_cast<long long>(rebalances));
}

/// Skips or fails a GPU test that cannot run here; selects this rank's GPU.
#define REQUIRE_GPU()                                                                          \
    do {                                                                                       \
        if (!cuda_compiled()) GTEST_SKIP() << "built without the CUDA backend";                \
        if (cuda_device_count() == 0) {                                                        \
            if (kSkipGpuTests) GTEST_SKIP() << "no GPU; the build has HOPPER_SKIP_GPU_TESTS=ON";  \
            FAIL() << "this CUDA build finds no GPU; configure with -DHOPPER_SKIP_GPU_TESTS=ON "   \
                      "to skip the GPU tests";                                                 \
        }                                                                                      \
        select_gpu_of_rank(world_comm().rank());                                               \
    } while (0)

#ifdef HOPPER_SKIP_GPU_TESTS
constexpr bool kSkipGpuTests = true;
#else
constexpr bool kSkipGpuTests = false;
#endif

TEST(DecomposedRun, ParticlesMatchOneRankBitForBit) {
    const Comm& comm = world_comm();
    const SceneDesc s = test::lattice_pile();
    const SimParams prm = make_sim_params(s);
    expect_one_rank_particles(make_decomposed_cpu_backend(derive_features(s), prm, comm,
                                                          default_slab_map(prm, comm.size()), 0),
                              "even slabs");
}

TEST(DecomposedRun, RunTimeRebalancingAndTheGraphMapChangeNoBit) {
    const Comm& comm = world_comm();
    const SceneDesc s = test::lattice_pile();
    const SimParams prm = make_sim_params(s);
    const OwnershipMap slabs = default_slab_map(prm, comm.size());
    // boundaries moved by the measured cost at every rebuild
    expect_one_rank_particles(make_decomposed_cpu_backend(derive_features(s), prm, comm, slabs, 1),
                              "slabs rebalanced at every rebuild");
#ifdef HOPPER_WITH_METIS
    const OwnershipMap graph =
        make_graph_map(slabs.grid, std::vector<double>(slabs.grid.cells(), 1.0), comm.size());
    expect_one_rank_particles(make_decomposed_cpu_backend(derive_features(s), prm, comm, graph, 1),
                              "METIS map, repartitioned at every rebuild");
#endif
}

/// Sphere b rests on sphere a (which rests on the floor), 20 degrees off the vertical: it rolls
/// off a under gravity and friction, a sustained contact whose tangential spring loads as the
/// pair shears.
SceneDesc rolling_pair() {
    return test::scene(R"(particles:
  diameter: 1.0e-3
  young_modulus: 0.7e9
  friction: 0.2
funnel:
  diameter: 15 d
  orifice_diameter: 3 d
time_step: 2.0e-6
pour:
  mode: given
  particles:
    - {position: [4.0e-3, 0, 0.5005e-3]}
    - {position: [4.342362e-3, 0, 1.441133e-3]}
)");
}

/// The pair's two history copies (in a's row and in b's) and where b is, from whichever ranks
/// own the two particles (gathered on rank 0).
struct PairProbe {
    int32_t has_a = 0, has_b = 0;  ///< the row entry was found
    Vec3 h_ab{}, h_ba{};
    Real z_b = 0;
    int32_t rank_of_b = -1;
};

PairProbe probe_pair(const Comm& comm, const Backend& b) {
    SimState s;
    b.store(s);
    PairProbe mine;
    const ContactRows& rows = s.rows;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        const int64_t id = s.particles.id[i];
        if (id == 1) {
            mine.z_b = s.particles.position[i].z;
            mine.rank_of_b = comm.rank();
        }
        for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k) {
            if (id == 0 && rows.partner_id[k] == 1) {
                mine.has_a = 1;
                mine.h_ab = rows.history[k];
            }
            if (id == 1 && rows.partner_id[k] == 0) {
                mine.has_b = 1;
                mine.h_ba = rows.history[k];
            }
        }
    }
    const std::vector<char> all = comm.gather(to_bytes(std::vector<PairProbe>{mine}));
    PairProbe out;
    for (const PairProbe& p : from_bytes<PairProbe>(all)) {
        if (p.has_a) out.has_a = 1, out.h_ab = p.h_ab;
        if (p.has_b) out.has_b = 1, out.h_ba = p.h_ba;
        if (p.rank_of_b >= 0) out.z_b = p.z_b, out.rank_of_b = p.rank_of_b;
    }
    return out;
}

/// Migration keeps the tangential spring: b's centre crosses a slab boundary while it rolls
/// off a, so b changes rank in the middle of a loaded contact (and before that the pair
/// straddles the boundary and is evaluated on both ranks). Both history copies must equal
/// the one-rank history bit for bit at every sample, and equal each other.
void expect_sheared_pair_keeps_history(BackendKind kind) {
    const Comm& comm = world_comm();
    const SceneDesc s = rolling_pair();
    const Features f = derive_features(s);
    const SimParams prm = make_sim_params(s);
    constexpr int kSamples = 120, kEvery = 100;
    auto run = [&](Backend& b) {
        SimState state;
        state.particles.rotation = true;
        Pourer(s, 0).insert(state.particles, -1e300);
        b.load(state);
        StepCounters c;
        std::vector<PairProbe> probes;
        for (int k = 0; k < kSamples; ++k) {
            b.advance(kEvery, c);
            probes.push_back(probe_pair(comm, b));
        }
        return probes;
    };
    auto whole = make_cpu_backend(f, prm);
    const std::vector<PairProbe> ref = run(*whole);
    // the loaded part of the roll (the probes are on rank 0): a boundary halfway down it
    std::vector<double> window{-1, -1, 0, 0};  // first and last loaded sample, z_b at both
    if (comm.rank() == 0)
        for (int k = 0; k < kSamples; ++k)
            if (ref[k].has_a && norm(ref[k].h_ab) > 0) {
                if (window[0] < 0) window[0] = k, window[2] = ref[k].z_b;
                window[1] = k, window[3] = ref[k].z_b;
            }
    if (comm.rank() != 0) window.assign(4, 0.0);
    comm.sum(window);  // rank 0's values on every rank
    const int first = static_cast<int>(window[0]), last = static_cast<int>(window[1]);
    ASSERT_GE(first, 0) << "the pair never loaded its spring";
    ASSERT_GT(window[2] - window[3], 0.05e-3) << "b hardly moved down while in contact";
    const Real z_cut = (window[2] + window[3]) / 2;
    const Real ghost = 2 * prm.max_radius + prm.skin;
    OwnershipMap map;
    map.grid.cell = ghost;
    map.grid.origin = {-prm.funnel.cylinder_radius - ghost, -prm.funnel.cylinder_radius - ghost,
                       z_cut - 3 * ghost};
    map.grid.nx = map.grid.ny = static_cast<int>(std::ceil(2 * (prm.funnel.cylinder_radius + ghost) / ghost));
    map.grid.nz = 10;
    map.ranks = comm.size();
    map.method = "slabs";
    map.owner.resize(map.grid.cells());
    for (int c = 0; c < map.grid.cells(); ++c)  // layers from 3 up (above z_cut): rank 1
        map.owner[c] = comm.size() > 1 && c / (map.grid.nx * map.grid.ny) >= 3 ? 1 : 0;
    auto split = make_decomposed_backend(kind, f, prm, comm, map, /*rebalance_every=*/0);
    const std::vector<PairProbe> got = run(*split);
    if (comm.rank() != 0) return;
    bool loaded_on_rank1 = false, loaded_on_rank0_after = false;
    for (int k = 0; k < kSamples; ++k) {
        EXPECT_EQ(got[k].has_a, ref[k].has_a) << "sample " << k;
        EXPECT_EQ(got[k].has_b, ref[k].has_b) << "sample " << k;
        EXPECT_EQ(0, std::memcmp(&got[k].h_ab, &ref[k].h_ab, sizeof(Vec3))) << "sample " << k;
        EXPECT_EQ(0, std::memcmp(&got[k].h_ba, &ref[k].h_ba, sizeof(Vec3))) << "sample " << k;
        EXPECT_EQ(0, std::memcmp(&got[k].h_ab, &got[k].h_ba, sizeof(Vec3))) << "sample " << k;
        const bool loaded = got[k].has_a && norm(got[k].h_ab) > 0;
        if (loaded && got[k].rank_of_b == 1) loaded_on_rank1 = true;
        if (loaded && got[k].rank_of_b == 0 && loaded_on_rank1) loaded_on_rank0_after = true;
    }
    if (comm.size() > 1) {
        EXPECT_TRUE(loaded_on_rank1 && loaded_on_rank0_after)
            << "b did not change rank during the loaded contact";
    }
    std::printf("sheared pair on %s, %d rank(s): loaded for samples %d-%d, boundary at z = %.4g mm, "
                "history identical to one rank at all %d samples\n",
                backend_name(kind), comm.size(), first, last, z_cut * 1e3, kSamples);
}

TEST(DecomposedRun, MigrationKeepsTheTangentialSpringOfAShearedPair) {
    expect_sheared_pair_keeps_history(BackendKind::Cpu);
}

/// The tiny hopper's result row over the ranks on `kind` equals the one-rank CPU row.
void expect_one_rank_row(BackendKind kind) {
    const Comm& comm = world_comm();
    const SceneDesc s = load_scene(HOPPER_SOURCE_DIR "/input/test_tiny_hopper.yaml");
    const SimParams prm = make_sim_params(s);
    ReplicaRun split(s, make_decomposed_backend(kind, derive_features(s), prm, comm,
                                                default_slab_map(prm, comm.size()), 20),
                     0, comm);
    const ReplicaResult a = split.run();
    ReplicaRun whole(s, make_cpu_backend(derive_features(s), prm));
    const ReplicaResult b = whole.run();
    test::expect_same_row(a, b);
}

TEST(DecomposedRun, HopperRowMatchesOneRank) { expect_one_rank_row(BackendKind::Cpu); }

// The GPU path: device gather of the ghost refreshes, staged through pinned memory. (Ranks
// sharing one GPU time-slice it, so a whole hopper run is the gpu test gpu_split_run_equals_the_cpu_run.)
TEST(DecomposedRunGpu, ParticlesMatchOneRankCpuBitForBit) {
    REQUIRE_GPU();
    const Comm& comm = world_comm();
    const SceneDesc s = test::lattice_pile();
    const SimParams prm = make_sim_params(s);
    const OwnershipMap slabs = default_slab_map(prm, comm.size());
    expect_one_rank_particles(make_decomposed_backend(BackendKind::Cuda, derive_features(s), prm, comm,
                                                      slabs, 1),
                              "GPU, slabs rebalanced at every rebuild");
}

TEST(DecomposedRunGpu, MigrationKeepsTheTangentialSpringOfAShearedPair) {
    REQUIRE_GPU();
    expect_sheared_pair_keeps_history(BackendKind::Cuda);
}



}  // namespace
