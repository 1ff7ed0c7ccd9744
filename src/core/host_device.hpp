#pragma once
/// HOPPER_HD marks functions callable from host and device code. It expands to
/// `__host__ __device__` under nvcc and to nothing otherwise, so the physics headers
/// compile unchanged in the CPU-only core library.
#if defined(__CUDACC__)
#define HOPPER_HD __host__ __device__
#else
#define HOPPER_HD
#endif
