#include "mpi/mpi_comm.hpp"

#include <mpi.h>

#include <cstdlib>
#include <string>

#include "core/error.hpp"

namespace hopper {

namespace {

void mpi_check(int rc, const char* call) {
    if (rc == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    throw RunError(std::string(call) + " failed: " + std::string(text, len));
}

class MpiComm final : public Comm {
public:
    MpiComm() {
        int ready = 0;
        MPI_Initialized(&ready);
        if (!ready) {
            mpi_check(MPI_Init(nullptr, nullptr), "MPI_Init");
            std::atexit([] {
                int done = 0;
                MPI_Finalized(&done);
                if (!done) MPI_Finalize();
            });
        }
        MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
        MPI_Comm_size(MPI_COMM_WORLD, &m_size);
    }
    int rank() const override { return m_rank; }
    int size() const override { return m_size; }
    int64_t sum(int64_t local) const override {
        int64_t total = 0;
        mpi_check(MPI_Allreduce(&local, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
        return total;
    }
    Real max(Real local) const override {
        Real m = 0;
        mpi_check(MPI_Allreduce(&local, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
        return m;
    }
    void sum(std::vector<double>& values) const override {
        mpi_check(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()),
                                MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD),
                  "MPI_Allreduce");
    }
    void barrier() const override { mpi_check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier"); }
    std::vector<char> gather(const std::vector<char>& local) const override {
        const int n = static_cast<int>(local.size());
        std::vector<int> counts(m_size), offsets(m_size, 0);
        mpi_check(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
        std::vector<char> all;
        if (m_rank == 0) {
            for (int r = 1; r < m_size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
            all.resize(offsets[m_size - 1] + counts[m_size - 1]);
        }
        mpi_check(MPI_Gatherv(local.data(), n, MPI_CHAR, all.data(), counts.data(), offsets.data(),
                              MPI_CHAR, 0, MPI_COMM_WORLD),
                  "MPI_Gatherv");
        return all;
    }

    std::vector<std::vector<char>> exchange(const std::vector<std::vector<char>>& send) const override {
        std::vector<int> send_counts(m_size), recv_counts(m_size), send_at(m_size, 0), recv_at(m_size, 0);
        for (int r = 0; r < m_size; ++r) send_counts[r] = static_cast<int>(send[r].size());
        mpi_check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT,
                               MPI_COMM_WORLD),
                  "MPI_Alltoall");
        std::vector<char> out, in;
        for (int r = 0; r < m_size; ++r) {
            send_at[r] = static_cast<int>(out.size());
            out.insert(out.end(), send[r].begin(), send[r].end());
            recv_at[r] = r == 0 ? 0 : recv_at[r - 1] + recv_counts[r - 1];
        }
        in.resize(recv_at[m_size - 1] + recv_counts[m_size - 1]);
        mpi_check(MPI_Alltoallv(out.data(), send_counts.data(), send_at.data(), MPI_CHAR, in.data(),
                                recv_counts.data(), recv_at.data(), MPI_CHAR, MPI_COMM_WORLD),
                  "MPI_Alltoallv");
        std::vector<std::vector<char>> received(m_size);
        for (int r = 0; r < m_size; ++r)
            received[r].assign(in.begin() + recv_at[r], in.begin() + recv_at[r] + recv_counts[r]);
        return received;
    }

private:
    int m_rank = 0, m_size = 1;
};

}  // namespace

const Comm& mpi_world_comm() {
    static const MpiComm comm;
    return comm;
}

}  // namespace hopper
