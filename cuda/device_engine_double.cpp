// The engine's host code for precision mode 'double' (one file per mode, as its kernels).
#include "cuda/device_engine_impl.hpp"

namespace hopper::cuda {
HOPPER_INSTANTIATE_ENGINES(Precision::Double)
}  // namespace hopper::cuda
