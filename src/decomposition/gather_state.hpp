#pragma once
#include "sim/backend.hpp"
#include "sim/comm.hpp"

namespace hopper {

/// Every rank's owned particles with their contact rows (SimState as Backend::store gives it on
/// each rank of a decomposition), gathered to rank 0 in id order, the rows' partner indices
/// resolved by id there: the state of the whole scene, whatever the rank count (snapshots and
/// checkpoints of a run over ranks). Collective; other ranks get an empty state.
SimState gather_state(const Comm& comm, const SimState& owned);

}  // namespace hopper
