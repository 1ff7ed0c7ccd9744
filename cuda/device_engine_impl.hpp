#pragma once
// The DeviceEngine's host code, included by one device_engine_<precision>.cpp per precision
// mode, which instantiates that mode's feature sets (HOPPER_INSTANTIATE_ENGINES); their kernels
// are instantiated beside them in engine_kernels_<precision>.cu.
#include "cuda/engine_graphs.hpp"
#include "cuda/engine_images.hpp"
#include "cuda/engine_setup.hpp"
#include "cuda/engine_slots.hpp"

#define HOPPER_INSTANTIATE_ENGINES(P)                          \
    template class DeviceEngine<FeatureSet<true, true, P>>;   \
    template class DeviceEngine<FeatureSet<true, false, P>>;  \
    template class DeviceEngine<FeatureSet<false, true, P>>;  \
    template class DeviceEngine<FeatureSet<false, false, P>>;
