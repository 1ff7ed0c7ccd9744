// A field declared once in the field list (state/particle_fields.hpp) travels everywhere:
// this build adds the field `tag` through tagged_field.hpp alone (compiled into every file of
// the core library it links, tests/CMakeLists.txt), and the tests follow it through the
// store, the records a particle migrates and is gathered in, a ghost's records, a checkpoint
// and a decomposed run's migrations, against the tag each particle was given.
#include <gtest/gtest.h>

#include <filesystem>

#include "decomposition/decomposed_backend.hpp"
#include "decomposition/gather_state.hpp"
#include "io/checkpoint.hpp"
#include "sim/pour.hpp"
#include "state/particle_record.hpp"
#include "tagged.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

SimState tagged_pile(const SceneDesc& s) {
    SimState state;
    state.particles.rotation = derive_features(s).friction;
    Pourer(s, 0).insert(state.particles, -1e300);
    test::tag_particles(state.particles);
    return state;
}

TEST(FieldTable, TheStoreKeepsTheExtraFieldThroughAppendAndCompaction) {
    SimState state = tagged_pile(test::lattice_pile());
    ParticleStore& p = state.particles;
    ASSERT_GT(p.size(), 100u);
    std::vector<uint8_t> keep(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) keep[i] = i % 3 != 1;
    p.compact(keep);
    test::expect_tagged(p, "compact");
    ParticleStore copy;
    copy.rotation = p.rotation;
    for (std::size_t i = 0; i < p.size(); ++i) copy.append_from(p, i);
    test::expect_tagged(copy, "append_from");
}

TEST(FieldTable, RecordsCarryTheExtraFieldAndGhostsGetItAtRebuildsOnly) {
    SimState state = tagged_pile(test::lattice_pile());
    const ParticleStore& p = state.particles;
    ParticleStore back;
    back.rotation = p.rotation;
    for (std::size_t i = 0; i < p.size(); ++i) append_particle(back, pack_particle(p, i));
    test::expect_tagged(back, "ParticleRecord");
    // kRebuild: in what a ghost is made of, not in its per-step refresh
    EXPECT_EQ(halo_bytes(true, FieldHalo::kRebuild) - halo_bytes(true, FieldHalo::kEveryStep),
              2 * sizeof(Real) + 2 * sizeof(Real));  // radius and mass, and the tag's two values
    ParticleStore ghosts;
    ghosts.rotation = true;
    for (std::size_t i = 0; i < p.size(); ++i) {
        GhostRecord<true> g{p.id[i], {}};
        pack_halo(p, i, 0, g.fields);
        ghosts.append(g.id, Vec3{}, Vec3{}, Vec3{}, 0, 0, Vec3{});
        unpack_halo(g.fields, ghosts, ghosts.size() - 1, 0);
    }
    test::expect_tagged(ghosts, "GhostRecord");
}

TEST(FieldTable, ACheckpointHoldsTheExtraField) {
    const SceneDesc s = test::lattice_pile();
    test::Engine e(s);
    e.advance(500);  // contact rows with histories
    SimState state = e.state();
    test::tag_particles(state.particles);
    const std::string path =
        (std::filesystem::temp_directory_path() / "hopper_field_table_checkpoint.h5").string();
    write_checkpoint(path, s, StageState{}, state);
    const Checkpoint back = read_checkpoint(path, s);
    std::filesystem::remove(path);
    ASSERT_EQ(back.state.particles.size(), state.particles.size());
    test::expect_tagged(back.state.particles, "checkpoint");
}

TEST(FieldTable, ADecomposedRunMigratesAndGathersTheExtraField) {
    // the pile falls through the slab boundaries (each rank's share changes at the rebuilds)
    const SceneDesc s = test::lattice_pile();
    const Comm& comm = world_comm();
    const SimParams params = make_sim_params(s);
    auto split = make_decomposed_cpu_backend(derive_features(s), params, comm,
                                             default_slab_map(params, comm.size()), 0);
    split->load(tagged_pile(s));
    StepCounters c;
    split->advance(3000, c);
    EXPECT_GT(c.rebuilds, 2) << "the run must migrate its particles a few times";
    SimState owned;
    split->store(owned);
    test::expect_tagged(owned.particles, "migration");
    const SimState all = gather_state(comm, owned);
    if (comm.rank() == 0) {
        EXPECT_EQ(all.particles.size(), 250u);
        test::expect_tagged(all.particles, "gather to rank 0");
    }
}

}  // namespace
