// Halo and migration plans with real MPI exchanges (run on 2 and 3 ranks): every ghost a rank
// receives is bit for bit the owner's particle, none within the ghost width is missing, and
// migrated particles arrive once each with everything they carry.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <random>
#include <set>

#include "core/bytes.hpp"
#include "decomposition/halo_plan.hpp"
#include "sim/comm.hpp"

using namespace hopper;

namespace {

constexpr Real kGhost = 2.2e-3;  // 2 r_max + skin for d = 1 mm, skin 0.2 d

/// What travels with a particle (a stand-in for its fields and contact rows).
struct Record {
    int64_t id;
    Vec3 x, v;
    Vec3 history[3];
};

/// The same random particles on every rank: a funnel 15 mm wide, 45 mm tall.
std::vector<Record> all_particles(int n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> xy(-7.4e-3, 7.4e-3), z(0, 45e-3), u(-1, 1);
    std::vector<Record> p(n);
    for (int i = 0; i < n; ++i) {
        p[i].id = i;
        p[i].x = {xy(rng), xy(rng), z(rng) * z(rng) / 45e-3};  // denser near the bottom
        p[i].v = {u(rng), u(rng), u(rng)};
        for (Vec3& h : p[i].history) h = {u(rng) * 1e-6, u(rng) * 1e-6, 0};
    }
    return p;
}

std::vector<OwnershipMap> maps(const std::vector<Record>& all, int ranks) {
    const CoarseGrid g = make_coarse_grid(7.5e-3, 0, 45e-3, kGhost);
    std::vector<Vec3> x;
    for (const Record& r : all) x.push_back(r.x);
    const std::vector<double> cost = cell_costs(g, x, {});
    std::vector<OwnershipMap> m{make_slab_map(g, cost, ranks)};
#ifdef HOPPER_WITH_METIS
    m.push_back(make_graph_map(g, cost, ranks));
#endif
    return m;
}

TEST(HaloExchange, EveryGhostIsTheOwnersParticleAndNoneIsMissing) {
    const Comm& comm = world_comm();
    const std::vector<Record> all = all_particles(4000, 7);
    for (const OwnershipMap& map : maps(all, comm.size())) {
        std::vector<Record> mine;
        std::vector<Vec3> x;
        for (const Record& r : all)
            if (map.owner_of(r.x) == comm.rank()) {
                mine.push_back(r);
                x.push_back(r.x);
            }
        const HaloPlan plan = plan_halo(map, comm.rank(), x, std::vector<uint8_t>(x.size(), 1));
        std::vector<std::vector<char>> send(comm.size());
        for (int r = 0; r < comm.size(); ++r) {
            std::vector<Record> out;
            for (int32_t i : plan.send[r]) out.push_back(mine[i]);
            send[r] = to_bytes(out);
        }
        std::map<int64_t, Record> ghosts;
        const auto received = comm.exchange(send);
        for (int r = 0; r < comm.size(); ++r)
            for (const Record& g : from_bytes<Record>(received[r])) {
                EXPECT_NE(r, comm.rank());
                EXPECT_TRUE(ghosts.emplace(g.id, g).second) << "ghost " << g.id << " twice";
                // exactly the owner's particle, bit for bit
                EXPECT_EQ(0, std::memcmp(&g, &all[g.id], sizeof(Record))) << "ghost " << g.id;
                EXPECT_EQ(map.owner_of(g.x), r);
            }
        // every other rank's particle within the ghost width of one of mine is a ghost here
        int needed = 0;
        for (const Record& a : mine)
            for (const Record& b : all)
                if (map.owner_of(b.x) != comm.rank() && norm(a.x - b.x) < kGhost) {
                    ++needed;
                    EXPECT_TRUE(ghosts.count(b.id)) << map.method << ": particle " << b.id
                                                    << " is missing on rank " << comm.rank();
                }
        if (comm.size() > 1) {
            EXPECT_GT(comm.sum(needed), 0) << "the test saw no boundary";
        }
    }
}

TEST(HaloExchange, MigrationDeliversEachParticleOnceWithWhatItCarries) {
    const Comm& comm = world_comm();
    std::vector<Record> all = all_particles(3000, 11);
    const OwnershipMap map = maps(all, comm.size()).front();
    std::vector<Record> mine;
    for (const Record& r : all)
        if (map.owner_of(r.x) == comm.rank()) mine.push_back(r);
    // every particle moves up to a cell; some fall out below the outlet
    std::mt19937_64 rng(100 + comm.rank());
    std::uniform_real_distribution<Real> step(-kGhost, kGhost);
    std::vector<Vec3> x;
    std::vector<uint8_t> active;
    for (Record& r : mine) {
        r.x = r.x + Vec3{step(rng), step(rng), step(rng)};
        x.push_back(r.x);
        active.push_back(r.x.z > 0.5e-3);
    }
    const std::vector<int32_t> dest = migration_destinations(map, x, active);
    std::vector<std::vector<Record>> out(comm.size());
    int64_t kept_local = 0;
    for (std::size_t i = 0; i < mine.size(); ++i) {
        if (dest[i] < 0) continue;
        out[dest[i]].push_back(mine[i]);
        ++kept_local;
    }
    std::vector<std::vector<char>> send;
    for (const auto& o : out) send.push_back(to_bytes(o));
    int64_t arrived = 0;
    for (const auto& b : comm.exchange(send))
        for (const Record& r : from_bytes<Record>(b)) {
            ++arrived;
            EXPECT_EQ(map.owner_of(r.x), comm.rank()) << "particle " << r.id << " at the wrong rank";
            // its history travelled with it unchanged
            EXPECT_EQ(0, std::memcmp(r.history, all[r.id].history, sizeof r.history));
            EXPECT_EQ(0, std::memcmp(&r.v, &all[r.id].v, sizeof r.v));
        }
    EXPECT_EQ(comm.sum(arrived), comm.sum(kept_local));  // none lost, none twice
}

}  // namespace
