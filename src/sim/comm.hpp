#pragma once
#include <cstdint>

#include "core/vec3.hpp"

namespace hopper {

/// Transport between ranks (design.md "MPI is transport only"): the simulation reduces its
/// global decisions through this interface and never calls MPI itself. SerialComm is the
/// one-rank implementation; an MPI one lives in mpi/.
class Comm {
public:
    virtual ~Comm() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    virtual int64_t sum(int64_t local) const = 0;
    virtual Real max(Real local) const = 0;
    virtual void barrier() const = 0;
};

class SerialComm final : public Comm {
public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    int64_t sum(int64_t local) const override { return local; }
    Real max(Real local) const override { return local; }
    void barrier() const override {}
};

}  // namespace hopper
