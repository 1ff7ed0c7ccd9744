// The engine's kernels for precision mode 'double' (one file per mode, so they compile in parallel).
#include "cuda/engine_kernels.cuh"

namespace hopper::cuda {
HOPPER_INSTANTIATE_KERNELS(Precision::Double)
}  // namespace hopper::cuda
