#pragma once
// What every part of the DeviceEngine's implementation shares: launch sizes and the kernels'
// view of the engine's buffers (DeviceView).
#include "cuda/device_engine.hpp"

#include <cub/device/device_radix_sort.cuh>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>
#include <type_traits>

#include "core/bytes.hpp"
#include "core/error.hpp"
#include "cuda/warp_lanes.hpp"
#include "model/features.hpp"
#include "physics/integration.hpp"
#include "physics/particle_forces.hpp"
#include "state/padded_rows.hpp"
#include "state/particle_record.hpp"

namespace hopper::cuda {

namespace {
constexpr int kBlock = 128;
constexpr uint32_t kNoCell = 0xffffffffu;
constexpr int64_t kMaxChunk = 250;  ///< steps captured in one graph at most

int blocks_for(int64_t n) { return static_cast<int>((n + kBlock - 1) / kBlock); }

/// Lanes per particle in the force kernel: a small pool has too few particles to hide the
/// latency of its loads, so it spreads each row over several lanes; a large one is bound by
/// bytes and takes one lane per particle. HOPPER_CUDA_LANES (1, 4 or 8) overrides (benchmarks).
int lanes_per_particle(int64_t particles) {
    if (const char* env = std::getenv("HOPPER_CUDA_LANES")) {
        const std::string v = env;
        if (v == "1" || v == "4" || v == "8") return std::stoi(v);
        throw RunError("HOPPER_CUDA_LANES must be 1, 4 or 8, not '" + v + "'");
    }
    // measured on an H100 (bench/results/cuda.md): 8 lanes win at 5,000 particles, 1 lane at
    // 40,000; spread the lanes while they stay within about 100,000 threads
    for (const int lanes : {8, 4})
        if (lanes * particles <= 100000) return lanes;
    return 1;
}
}  // namespace

template <class T>
using DevicePtr = T*;

/// The largest element of any particle field (the reorder's scratch holds one plane of it).
constexpr std::size_t largest_field() {
    std::size_t b = 0;
#define HOPPER_FIELD_SIZE(T, name, width, use, halo, role) b = sizeof(T) > b ? sizeof(T) : b;
    HOPPER_PARTICLE_FIELDS(HOPPER_FIELD_SIZE)
#undef HOPPER_FIELD_SIZE
    return b;
}
constexpr std::size_t kLargestField = largest_field();

/// Plain pointers and sizes for the kernels (passed by value): a pointer per particle field,
/// named as in the list (a field of width w is w planes of `total` values; `active` holds a
/// ParticleState), and one per buffer of the engine's other list (engine_buffers.hpp).
struct DeviceView : ParticleFields<DevicePtr> {
#define HOPPER_VIEW_POINTER(T, name, copies, role) Copies<T*, copies> name;
    HOPPER_ENGINE_BUFFERS(HOPPER_VIEW_POINTER)
#undef HOPPER_VIEW_POINTER
    int64_t n, total;
    int slots;
    CellGridSpec grid;
    ForceParams fp;
    Real skin;
};

/// A view pointer (or the two of a double buffer) at its engine buffer(s).
template <class T>
void point_at(T*& to, DeviceBuffer<T>& from) {
    to = from.data();
}
template <class T, std::size_t N>
void point_at(T* (&to)[N], DeviceBuffer<T> (&from)[N]) {
    for (std::size_t k = 0; k < N; ++k) to[k] = from[k].data();
}

/// The physics' view of the engine's particles (physics/particle_view.hpp): every field of the
/// list, and the slot-local ids (cell order is not id order).
HOPPER_HD inline ParticleView view_of(const DeviceView& d) {
    ParticleView view;
#define HOPPER_VIEW_FIELD(T, name, width, use, halo, role) view.name = d.name;
    HOPPER_PARTICLE_FIELDS(HOPPER_VIEW_FIELD)
#undef HOPPER_VIEW_FIELD
    view.id = d.id;
    return view;
}

}  // namespace hopper::cuda
