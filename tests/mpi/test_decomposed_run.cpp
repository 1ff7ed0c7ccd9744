// One scene over several ranks (slabs along the funnel axis): the same particles, bit for bit,
// and the same result row as on one rank. Run under mpiexec with 1, 2 and 3 ranks. The GPU
// cases (one GPU per rank; ranks share a GPU when there are fewer) are skipped in a build
// without CUDA; with CUDA and no GPU they fail unless the build has DEM_SKIP_GPU_TESTS=ON.
#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "sim/backend_factory.hpp"
#include "sim/decomposition.hpp"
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
            if (kSkipGpuTests) GTEST_SKIP() << "no GPU; the build has DEM_SKIP_GPU_TESTS=ON";  \
            FAIL() << "this CUDA build finds no GPU; configure with -DDEM_SKIP_GPU_TESTS=ON "   \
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

// The GPU path: device gather of the ghost refreshes, staged through pinned memory.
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

TEST(DecomposedRunGpu, HopperRowMatchesOneRankCpu) {
    REQUIRE_GPU();
    expect_one_rank_row(BackendKind::Cuda);
}

}  // namespace
