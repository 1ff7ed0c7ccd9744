// The engine's variants of precision mode 'double' (one file per mode, so they compile in parallel).
#include "cuda/device_engine_impl.cuh"

namespace hopper::cuda {
HOPPER_INSTANTIATE_ENGINES(Precision::Double)
}  // namespace hopper::cuda
