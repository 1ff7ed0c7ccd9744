// The CPU's half-list force loop (cpu/force_loops.hpp, compute_forces) against the per-row sum
// both backends define (physics/particle_forces.hpp, particle_forces): every pair computed once
// and read by both of its rows must give the same bits as each row computing it for itself,
// forces, torques and every stored history, with glued and removed particles, ghosts and rows
// without a half list.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <random>

#include "cpu/force_loops.hpp"
#include "cpu/half_list.hpp"
#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "state/contact_rows_builder.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

using Friction = FeatureSet<true, false, Precision::Double>;
using MixedFriction = FeatureSet<true, false, Precision::Mixed>;

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

/// A jittered, slightly overlapping lattice of study spheres (radii within 3 %) on the floor of a 10 d funnel,
/// moving and spinning at random, with random tangential histories (the same in both rows of a
/// pair, as the backends keep them); particle 7 is glued, particle 23 removed but still listed.
struct Pack {
    SimParams prm;
    SimState state;
    HalfList half;
};

Pack random_pack() {
    const SceneDesc s = test::scene(test::study_particles_yaml(0.8) +
                                    "  count: 400\nfunnel:\n  diameter: 10 d\n  orifice_diameter: 3 d\n");
    Pack out{make_sim_params(s), {}};
    const Real d = s.diameter, r = d / 2, m = s.particle_mass();
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<Real> u(-1, 1);
    ParticleStore& p = out.state.particles;
    int64_t id = 0;
    for (int z = 0; z < 4; ++z)
        for (int y = -4; y <= 4; ++y)
            for (int x = -4; x <= 4; ++x) {
                const Vec3 c{x * 0.97 * d + 0.02 * d * u(rng), y * 0.97 * d + 0.02 * d * u(rng),
                             r * 0.999 + z * 0.97 * d + 0.02 * d * u(rng)};
                if (c.x * c.x + c.y * c.y > (4.6 * d) * (4.6 * d)) continue;
                const Real ri = r * (1 + 0.03 * u(rng));  // polydisperse: a's and b's lever arms differ
                p.append(id++, c, {0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)},
                         {20 * u(rng), 20 * u(rng), 20 * u(rng)}, ri, m * std::pow(ri / r, 3), out.prm.gravity);
            }
    for (auto& h : p.wall_history) h = {1e-8 * u(rng), 1e-8 * u(rng), 0};
    p.active[7] = kFixedParticle;
    p.active[23] = 0;
    out.prm.max_radius = 1.03 * r;
    ContactRows& rows = out.state.rows;
    build_contact_rows(p, out.prm.skin, out.prm.max_radius, ContactRows{}, {}, true, rows);
    link_half_list(rows, out.half);
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k)
            if (rows.partner[k] > static_cast<int32_t>(i)) {
                rows.history[k] = {1e-8 * u(rng), 1e-8 * u(rng), 1e-8 * u(rng)};
                rows.history[out.half.mirror[k]] = rows.history[k];
            }
    return out;
}

/// Each moving (owned) particle's sum by particle_forces over its own row, in place.
template <class FS = Friction>
void per_row_forces(const SimParams& prm, ParticleStore& p, ContactRows& rows, const uint8_t* owned) {
    const ParticleView view = view_of(p, true);
    const ForceParams fp = force_params(prm);
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.active[i] != kMovingParticle || (owned && !owned[i])) continue;
        const RowView row{rows.partner.data(), rows.history.data(), rows.row_start[i], 1,
                          static_cast<int32_t>(rows.row_start[i + 1] - rows.row_start[i])};
        const ForceTorque ft = particle_forces<FS>(fp, prm.funnel, true, view, i, row,
                                                         WallHistoryView{&p.wall_history[i * kWallSlots], 1});
        p.force[i] = ft.force;
        p.torque[i] = ft.torque;
    }
}

/// Forces, torques and every history (particle rows and walls) bit for bit.
void expect_same_bits(const SimState& a, const SimState& b) {
    int touching = 0;
    for (std::size_t i = 0; i < a.particles.size(); ++i) {
        EXPECT_TRUE(same_bits(a.particles.force[i], b.particles.force[i])) << "force on " << i;
        EXPECT_TRUE(same_bits(a.particles.torque[i], b.particles.torque[i])) << "torque on " << i;
    }
    for (std::size_t k = 0; k < a.rows.history.size(); ++k) {
        EXPECT_TRUE(same_bits(a.rows.history[k], b.rows.history[k])) << "history of entry " << k;
        touching += norm2(a.rows.history[k]) > 0;
    }
    for (std::size_t k = 0; k < a.particles.wall_history.size(); ++k)
        EXPECT_TRUE(same_bits(a.particles.wall_history[k], b.particles.wall_history[k])) << "wall slot " << k;
    EXPECT_GT(touching, 1000) << "the pack should have many contacts with history";
}

}  // namespace

/// The half list on `threads` threads against every row for itself, over 3 steps (histories
/// carried from step to step alike).
template <class FS>
void expect_half_list_equals_rows(const Pack& pack, int threads) {
    SimState half = pack.state, reference = pack.state;
    PairScratch scratch;
    omp_set_num_threads(threads);
    for (int step = 0; step < 3; ++step) {
        compute_forces<FS>(pack.prm, true, half.particles, half.rows, pack.half, scratch);
        per_row_forces<FS>(pack.prm, reference.particles, reference.rows, nullptr);
    }
    omp_set_num_threads(1);
    expect_same_bits(half, reference);
}

TEST(HalfList, EveryPairOnceGivesTheBitsOfEveryRowForItself) {
    const Pack pack = random_pack();
    ASSERT_TRUE(pack.half.links(pack.state.rows));
    ASSERT_GT(pack.half.pairs, 2 * static_cast<int64_t>(pack.state.particles.size()));
    // 1 thread: one block; 2 and 3: pairs crossing blocks (the lattice's layers are in index
    // order), a middle block with both kinds
    for (int threads = 1; threads <= 3; ++threads) {
        SCOPED_TRACE(testing::Message() << threads << " threads");
        expect_half_list_equals_rows<Friction>(pack, threads);
    }
    // the glued particle gets no force; its partners feel it as a body of infinite mass
    SimState half = pack.state;
    PairScratch scratch;
    compute_forces<Friction>(pack.prm, true, half.particles, half.rows, pack.half, scratch);
    EXPECT_TRUE(same_bits(half.particles.force[7], pack.state.particles.force[7]));
}

TEST(HalfList, EveryParticleMovingAndMixedPrecisionAgreeToo) {
    Pack pack = random_pack();
    pack.state.particles.active[7] = pack.state.particles.active[23] = kMovingParticle;  // every one gets forces
    for (int threads = 1; threads <= 2; ++threads) {
        SCOPED_TRACE(testing::Message() << threads << " threads");
        expect_half_list_equals_rows<Friction>(pack, threads);
        expect_half_list_equals_rows<MixedFriction>(pack, threads);  // slots, not lanes
    }
}

/// forces_and_second_kick on 2 threads against compute_forces followed by second_half on
/// each moving particle, with the rows' half list or without (each row its own pairs).
template <class FS>
void expect_fused_kick_equals_kick_after_forces(bool half_list) {
    Pack pack = random_pack();
    if (!half_list) pack.half.clear();
    SimState fused = pack.state, apart = pack.state;
    PairScratch scratch_fused, scratch_apart;
    omp_set_num_threads(2);
    forces_and_second_kick<FS>(pack.prm, true, fused.particles, fused.rows, pack.half, scratch_fused);
    compute_forces<FS>(pack.prm, true, apart.particles, apart.rows, pack.half, scratch_apart);
    omp_set_num_threads(1);
    ParticleStore& p = apart.particles;
    int kicked = 0, moving = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_TRUE(same_bits(fused.particles.force[i], p.force[i])) << "force on " << i;
        moving += p.active[i] == kMovingParticle;
        if (p.active[i] == kMovingParticle)
            second_half<FS>({p.position[i], p.velocity[i], &p.omega[i], p.force[i], p.torque[i], p.mass[i],
                             p.radius[i]},
                            pack.prm.dt);
        EXPECT_TRUE(same_bits(fused.particles.velocity[i], p.velocity[i])) << "velocity of " << i;
        EXPECT_TRUE(same_bits(fused.particles.omega[i], p.omega[i])) << "spin of " << i;
        kicked += !same_bits(p.velocity[i], pack.state.particles.velocity[i]);
    }
    EXPECT_EQ(kicked, moving) << "every moving particle, and only they, should have been kicked";
}

TEST(HalfList, TheFusedKickIsTheSecondHalfKickOfTheForces) {
    expect_fused_kick_equals_kick_after_forces<Friction>(true);
    expect_fused_kick_equals_kick_after_forces<MixedFriction>(true);
    expect_fused_kick_equals_kick_after_forces<Friction>(false);
    expect_fused_kick_equals_kick_after_forces<FeatureSet<false, false, Precision::Double>>(false);
}

TEST(HalfList, GhostsAndRowsWithoutAHalfListAgreeToo) {
    const Pack pack = random_pack();
    // the particles of the upper layers are ghosts: only the owned get forces, and a pair with
    // a ghost as body a is computed by the owned row
    std::vector<uint8_t> owned(pack.state.particles.size());
    for (std::size_t i = 0; i < owned.size(); ++i) owned[i] = pack.state.particles.position[i].z < 1.5e-3;
    SimState half = pack.state, reference = pack.state, unlinked = pack.state;
    PairScratch scratch, scratch_unlinked;
    compute_forces<Friction>(pack.prm, true, half.particles, half.rows, pack.half, scratch, owned.data());
    compute_forces<Friction>(pack.prm, true, unlinked.particles, unlinked.rows, HalfList{}, scratch_unlinked,
                             owned.data());
    per_row_forces(pack.prm, reference.particles, reference.rows, owned.data());
    expect_same_bits(half, reference);
    expect_same_bits(unlinked, reference);
}

TEST(HalfList, APairListedInOneRowOnlyGetsNoHalfList) {
    // rows 0: {1, 2}, 1: {0}, 2: {} (the pair 0-2 is missing from row 2)
    ContactRows rows;
    rows.row_start = {0, 2, 3, 3};
    rows.partner = {1, 2, 0};
    rows.partner_id = {1, 2, 0};
    HalfList half;
    link_half_list(rows, half);
    EXPECT_FALSE(half.links(rows));
    rows.row_start.back() = 4;  // the mirror of 0-2 added: every pair in both rows
    rows.partner.push_back(0);
    rows.partner_id.push_back(0);
    link_half_list(rows, half);
    ASSERT_TRUE(half.links(rows));
    EXPECT_EQ(half.pairs, 2);
    EXPECT_EQ(half.mirror, (std::vector<int64_t>{2, 3, 0, 1}));
    EXPECT_EQ(half.pair_slot, (std::vector<int32_t>{0, 1, 0, 1}));
    EXPECT_EQ(half.own_begin(rows, 0), 0);
    EXPECT_EQ(half.own_begin(rows, 1), 3);
}
