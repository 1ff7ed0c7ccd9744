#pragma once
#include "sim/comm.hpp"

namespace hopper {

/// MPI_COMM_WORLD behind the Comm interface (docs/architecture.md "MPI is transport only"). MPI is
/// initialised on the first call and finalised when the program exits.
const Comm& mpi_world_comm();

}  // namespace hopper
