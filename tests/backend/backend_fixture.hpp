#pragma once
// The fixture of the tests that run once per backend (README.md "Tests"): the CPU backend and,
// in a CUDA build, the CUDA backend. Without a GPU the CUDA instances fail, unless the build
// was configured with HOPPER_SKIP_GPU_TESTS=ON (CI).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "backends/backend_factory.hpp"

namespace hopper::test {

class PerBackend : public ::testing::TestWithParam<BackendKind> {
protected:
    void SetUp() override {
        if (GetParam() != BackendKind::Cuda || cuda_device_count() > 0) return;
#ifdef HOPPER_SKIP_GPU_TESTS
        GTEST_SKIP() << "no GPU; skipped because the build has HOPPER_SKIP_GPU_TESTS=ON";
#else
        FAIL() << "this CUDA build finds no GPU; run it on a machine with one, or configure "
                  "with -DHOPPER_SKIP_GPU_TESTS=ON to skip these tests";
#endif
    }
    BackendKind kind() const { return GetParam(); }
};

/// The backends this build has.
inline std::vector<BackendKind> compiled_backends() {
    std::vector<BackendKind> b{BackendKind::Cpu};
    if (cuda_compiled()) b.push_back(BackendKind::Cuda);
    return b;
}

inline std::string backend_test_name(const ::testing::TestParamInfo<BackendKind>& info) {
    return backend_name(info.param);
}

}  // namespace hopper::test
