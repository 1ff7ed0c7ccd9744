#pragma once
// The DeviceEngine, included by one device_engine_<precision>.cu per precision mode, which
// instantiates that mode's feature sets (HOPPER_INSTANTIATE_ENGINES).
#include "cuda/engine_graphs.cuh"
#include "cuda/engine_images.cuh"
#include "cuda/engine_setup.cuh"
#include "cuda/engine_slots.cuh"

#define HOPPER_INSTANTIATE_ENGINES(P)                          \
    template class DeviceEngine<FeatureSet<true, true, P>>;   \
    template class DeviceEngine<FeatureSet<true, false, P>>;  \
    template class DeviceEngine<FeatureSet<false, true, P>>;  \
    template class DeviceEngine<FeatureSet<false, false, P>>;
