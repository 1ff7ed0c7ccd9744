#pragma once
#include <cuda_runtime_api.h>

#include <string>

#include "core/error.hpp"

namespace hopper::cuda {

/// Throws RunError naming the failed call and the CUDA error; every CUDA call goes through it.
inline void check(cudaError_t e, const char* call, const char* file, int line) {
    if (e == cudaSuccess) return;
    throw RunError(std::string("CUDA error ") + cudaGetErrorName(e) + " (" +
                   cudaGetErrorString(e) + ") in " + call + " at " + file + ":" +
                   std::to_string(line));
}

}  // namespace hopper::cuda

#define HOPPER_CUDA_CHECK(call) ::hopper::cuda::check((call), #call, __FILE__, __LINE__)
/// After a kernel launch: a bad launch configuration shows here, not later.
#define HOPPER_CUDA_LAUNCHED() HOPPER_CUDA_CHECK(cudaGetLastError())
