// The engine's kernels for precision mode 'float' (one file per mode, so they compile in parallel).
#include "cuda/engine_kernels.cuh"

namespace hopper::cuda {
HOPPER_INSTANTIATE_KERNELS(Precision::Float)
}  // namespace hopper::cuda
