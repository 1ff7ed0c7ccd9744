#include "sim/comm.hpp"

#ifdef HOPPER_WITH_MPI
#include "mpi/mpi_comm.hpp"
#endif

namespace hopper {

const Comm& world_comm() {
#ifdef HOPPER_WITH_MPI
    return mpi_world_comm();
#else
    static const SerialComm serial;
    return serial;
#endif
}

}  // namespace hopper
