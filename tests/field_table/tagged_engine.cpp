// The GPU engine's host code of one feature set (friction, flat funnel, double), compiled with
// the extra field of tagged_field.hpp for the field-table GPU test (its kernels:
// tagged_engine_kernels.cu).
#include "cuda/device_engine_impl.hpp"

namespace hopper::cuda {
template class DeviceEngine<FeatureSet<true, false, Precision::Double>>;
}  // namespace hopper::cuda
