// The GPU engine of one feature set (friction, flat funnel, double), compiled with the extra
// field of tagged_field.hpp for the field-table GPU test.
#include "cuda/device_engine_impl.cuh"

namespace hopper::cuda {
template class DeviceEngine<FeatureSet<true, false, Precision::Double>>;
}  // namespace hopper::cuda
