// The extra field of tagged_field.hpp on the GPU: through a slot's load and store, the
// reorder into cell order at every rebuild, a replica started from its pour plan, and the pool
// image an engine is saved to and another resumes from. Fails, not skips, without a GPU.
#include <gtest/gtest.h>

#include "cuda/device_engine.hpp"
#include "sim/pour.hpp"
#include "tagged.hpp"
#include "test_support.hpp"

using namespace hopper;

namespace {

using FS = FeatureSet<true, false, Precision::Double>;

TEST(FieldTableGpu, TheExtraFieldTravelsThroughSlotsRebuildsAndImages) {
    const SceneDesc s = test::lattice_pile();
    const SimParams params = make_sim_params(s);
    SimState state;
    state.particles.rotation = true;
    Pourer(s, 0).insert(state.particles, -1e300);
    test::tag_particles(state.particles);
    PourPlan plan = Pourer(s, 1).plan();
    test::tag_particles(plan.particles);

    cuda::DeviceEngine<FS> engine(params, 2, s.check_every);
    engine.load_slot(0, state.particles, state.rows, StepCounters{}, true);
    engine.start_replica(1, plan);
    engine.advance(4 * s.check_every, true);  // the pile falls: rebuilds reorder every field
    SimState out;
    engine.store_slot(0, out.particles, out.rows);
    EXPECT_EQ(out.particles.size(), state.particles.size());
    test::expect_tagged(out.particles, "slot load, rebuilds, slot store");
    engine.store_slot(1, out.particles, out.rows);
    EXPECT_GT(out.particles.size(), 0u);
    test::expect_tagged(out.particles, "a replica started from its plan");

    cuda::DeviceEngine<FS>::Image image;
    engine.save_image(image);
    cuda::DeviceEngine<FS> resumed(params, 2, s.check_every);
    resumed.load_image(image);
    resumed.advance(s.check_every, true);
    resumed.store_slot(0, out.particles, out.rows);
    test::expect_tagged(out.particles, "pool image");
}

}  // namespace
