// The wall-time budget of a study run: which replicas may still start, and when the run
// stops. The expected duration of a replica comes from the rows of its configuration.
#include <gtest/gtest.h>

#include "study/wall_time_budget.hpp"

using namespace hopper;

namespace {
ReplicaResult row(int configuration, double wall_seconds) {
    ReplicaResult r;
    r.configuration = configuration;
    r.wall_seconds = wall_seconds;
    return r;
}
}  // namespace

TEST(WallTimeBudget, WithoutABudgetEverythingStartsAndNothingStops) {
    const WallTimeBudget b(0, {row(0, 50)});
    EXPECT_FALSE(b.limited());
    EXPECT_TRUE(b.admits(0, 1e9));
    EXPECT_FALSE(b.spent(1e9));
}

TEST(WallTimeBudget, AReplicaStartsOnlyWhenItsConfigurationsReplicasEndInTime) {
    WallTimeBudget b(100, {});
    EXPECT_TRUE(b.admits(0, 99)) << "nothing known yet: no estimate, so it starts";
    b.finished(row(0, 30));
    b.finished(row(0, 20));
    b.finished(row(1, 60));
    EXPECT_DOUBLE_EQ(b.expected_seconds(0), 25);
    EXPECT_TRUE(b.admits(0, 74));
    EXPECT_FALSE(b.admits(0, 75)) << "75 + 25 s would reach the end of the budget";
    EXPECT_TRUE(b.admits(1, 39));
    EXPECT_FALSE(b.admits(1, 40));
    EXPECT_DOUBLE_EQ(b.expected_seconds(2), 110.0 / 3) << "an unseen configuration: all rows";
    EXPECT_FALSE(b.spent(99.9));
    EXPECT_TRUE(b.spent(100));
}

TEST(WallTimeBudget, EarlierRunsEstimateUntilThisRunHasRowsOfItsOwn) {
    WallTimeBudget b(100, {row(0, 80), row(1, 10)});
    EXPECT_DOUBLE_EQ(b.expected_seconds(0), 80);
    EXPECT_FALSE(b.admits(0, 21));
    b.finished(row(0, 40));  // this run is faster (another card, a smaller pool)
    EXPECT_DOUBLE_EQ(b.expected_seconds(0), 40);
    EXPECT_TRUE(b.admits(0, 59));
    EXPECT_DOUBLE_EQ(b.expected_seconds(1), 10) << "its own earlier rows before other configurations'";
    EXPECT_DOUBLE_EQ(b.expected_seconds(7), 40) << "this run's rows before earlier runs'";
}
