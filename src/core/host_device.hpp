#pragma once
/// HOPPER_HD marks functions callable from host and device code. It expands to
/// `__host__ __device__` under nvcc and to nothing otherwise, so the physics headers
/// compile unchanged in the CPU-only core library.
#if defined(__CUDACC__)
#define HOPPER_HD __host__ __device__
#else
#define HOPPER_HD
#endif

/// HOPPER_FORCE_INLINE asks the compiler to inline a small hot function whatever its size
/// heuristics say (the per-contact physics, called once per contact per step; inlined, its
/// arguments stay in registers).
#if defined(__CUDACC__)
#define HOPPER_FORCE_INLINE __forceinline__
#elif defined(__GNUC__)
#define HOPPER_FORCE_INLINE inline __attribute__((always_inline))
#else
#define HOPPER_FORCE_INLINE inline
#endif
