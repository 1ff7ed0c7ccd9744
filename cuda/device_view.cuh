#pragma once
// What every kernel of the DeviceEngine shares: launch sizes and the headers of the physics it
// runs; the kernels read the engine's buffers through a DeviceView (cuda/device_view.hpp).
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/bytes.hpp"
#include "cuda/device_view.hpp"
#include "cuda/warp_lanes.hpp"
#include "model/features.hpp"
#include "physics/integration.hpp"
#include "physics/particle_forces.hpp"
#include "state/particle_record.hpp"

namespace hopper::cuda {

namespace {
constexpr int kBlock = 128;

int blocks_for(int64_t n) { return static_cast<int>((n + kBlock - 1) / kBlock); }
}  // namespace

}  // namespace hopper::cuda
