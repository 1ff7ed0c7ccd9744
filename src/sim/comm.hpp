#pragma once
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace hopper {

/// Transport between ranks (docs/architecture.md "MPI is transport only"): the simulation reduces its
/// global decisions through this interface and never calls MPI itself. SerialComm is the
/// one-rank implementation; an MPI one lives in mpi/.
class Comm {
public:
    virtual ~Comm() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    virtual int64_t sum(int64_t local) const = 0;
    virtual Real max(Real local) const = 0;
    /// Element-wise sum over the ranks, in place (the same on every rank).
    virtual void sum(std::vector<double>& values) const = 0;
    virtual void barrier() const = 0;
    /// Every rank's bytes, concatenated in rank order, on rank 0 (empty elsewhere).
    virtual std::vector<char> gather(const std::vector<char>& local) const = 0;
    /// send[r] goes to rank r; returns what each rank sent to this one (halo and migration).
    virtual std::vector<std::vector<char>> exchange(const std::vector<std::vector<char>>& send) const = 0;
};

class SerialComm final : public Comm {
public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    int64_t sum(int64_t local) const override { return local; }
    Real max(Real local) const override { return local; }
    void sum(std::vector<double>&) const override {}
    void barrier() const override {}
    std::vector<char> gather(const std::vector<char>& local) const override { return local; }
    std::vector<std::vector<char>> exchange(const std::vector<std::vector<char>>& send) const override {
        return send;
    }
};

/// The communicator of all ranks this process was started with: MPI_COMM_WORLD in a build
/// with MPI (MPI is initialised on first use and finalised at exit), SerialComm otherwise.
const Comm& world_comm();

}  // namespace hopper
