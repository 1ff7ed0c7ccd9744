#pragma once
// The kernels' view of a DeviceEngine's buffers (DeviceView), which the host builds and the
// launch functions (cuda/engine_kernels.hpp) pass by value: host code, no kernels.
#include <cstddef>
#include <cstdint>

#include "cuda/device_engine.hpp"
#include "physics/particle_forces.hpp"
#include "physics/particle_view.hpp"

namespace hopper::cuda {

constexpr uint32_t kNoCell = 0xffffffffu;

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
