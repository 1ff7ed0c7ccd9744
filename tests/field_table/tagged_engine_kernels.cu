// The GPU engine's kernels of the feature set of tagged_engine.cpp, with the extra field.
#include "cuda/engine_kernels.cuh"

namespace hopper::cuda {
template struct EngineKernels<FeatureSet<true, false, Precision::Double>>;
}  // namespace hopper::cuda
