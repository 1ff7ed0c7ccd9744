// The engine's kernels for precision mode 'mixed' (one file per mode, so they compile in parallel).
#include "cuda/engine_kernels.cuh"

namespace hopper::cuda {
HOPPER_INSTANTIATE_KERNELS(Precision::Mixed)
}  // namespace hopper::cuda
