// Counter-based RNG: a pure function of (seed, counter) with uniform output.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"

using namespace hopper;

TEST(Rng, Philox4x32KnownAnswer) {
    // Known-answer vector of Random123 (kat_vectors: philox4x32_10, zero key and counter)
    const Philox4x32 r = philox4x32_10(0, 0, 0, 0, 0);
    EXPECT_EQ(r.v[0], 0x6627e8d5u);
    EXPECT_EQ(r.v[1], 0xe169c58du);
    EXPECT_EQ(r.v[2], 0xbc57ac4cu);
    EXPECT_EQ(r.v[3], 0x9b00dbd8u);
}

TEST(Rng, SameCounterSameNumbersDifferentCounterDifferent) {
    const Uniform4 a = random_uniform4(5, 0, 17, RngPurpose::InsertPosition, 3);
    const Uniform4 b = random_uniform4(5, 0, 17, RngPurpose::InsertPosition, 3);
    const Uniform4 c = random_uniform4(5, 0, 18, RngPurpose::InsertPosition, 3);
    const Uniform4 d = random_uniform4(6, 0, 17, RngPurpose::InsertPosition, 3);
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(a.u[k], b.u[k]);
        EXPECT_NE(a.u[k], c.u[k]);
        EXPECT_NE(a.u[k], d.u[k]);
    }
}

TEST(Rng, UniformMeanAndVariance) {
    double sum = 0, sum2 = 0;
    const int n = 200000;
    for (int i = 0; i < n / 4; ++i) {
        const Uniform4 u = random_uniform4(1, 0, i, RngPurpose::Bench, 0);
        for (double x : u.u) {
            ASSERT_GE(x, 0);
            ASSERT_LT(x, 1);
            sum += x;
            sum2 += x * x;
        }
    }
    const double mean = sum / n, var = sum2 / n - mean * mean;
    EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / n));
    EXPECT_NEAR(var, 1.0 / 12, 0.002);
}
