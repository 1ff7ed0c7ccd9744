#include <algorithm>
#include <memory>
#include <vector>

#include "backends/backend_factory.hpp"
#include "cuda/device_engine.hpp"
#include "decomposition/decomposed_backend_of.hpp"

namespace hopper {

namespace {

/// A rank's local state on the GPU (DecomposedBackendOf's `Local`): owned particles and ghosts
/// in one host-driven slot of a DeviceEngine, loaded at each rebuild with the rows the host
/// planned (indices = particle ids, so the host's index lists map straight to the device).
/// Between rebuilds the steps run on the device; a ghost refresh is packed there by a gather
/// kernel, staged through pinned host memory for the exchange and scattered back on the
/// receiving side. (CUDA-aware MPI is not used: every transfer goes through the host.)
template <class FS>
class CudaLocal {
public:
    explicit CudaLocal(const SimParams& params) : m_params(params) {}

    void upload(LocalState& s, bool baffle_closed) {
        int64_t needed = 1;
        for (int64_t id : s.p.id) needed = std::max(needed, id + 1);
        if (!m_engine || needed > m_engine->capacity()) {
            SimParams p = m_params;
            p.capacity = std::max(needed, m_params.capacity);
            m_engine = std::make_unique<cuda::DeviceEngine<FS>>(p, 1, 1);
        }
        m_engine->load_slot(0, s.p, s.rows, StepCounters{}, baffle_closed, /*rebuild=*/false, &s.owned);
        const std::size_t R = s.send.size();
        m_send.resize(R);
        m_ghosts.resize(R);
        std::size_t most = 1;
        for (std::size_t r = 0; r < R; ++r) {
            to_device_ids(s, s.send[r], m_send[r]);
            to_device_ids(s, s.ghost_slots[r], m_ghosts[r]);
            m_engine->synchronize();  // the host lists go out of scope
            most = std::max({most, s.send[r].size(), s.ghost_slots[r].size()});
        }
        if (m_updates.size() < most) m_updates.resize(most);
        m_staging.reserve(most);
    }

    FirstHalfStep first_half(LocalState&) { return m_engine->first_half_step(); }

    using Update = GhostUpdate<FS::kFriction>;

    std::vector<Update> pack(const LocalState& s, int rank) {
        const std::size_t n = s.send[rank].size();
        if (n == 0) return {};
        m_engine->pack_ghosts(m_send[rank].data(), static_cast<int64_t>(n), m_updates.data());
        m_updates.download(m_staging.data(), n, 0, stream());
        m_engine->synchronize();
        return std::vector<Update>(m_staging.data(), m_staging.data() + n);
    }

    void unpack(LocalState&, int rank, const std::vector<Update>& u) {
        if (u.empty()) return;
        std::copy(u.begin(), u.end(), m_staging.data());
        m_updates.upload(m_staging.data(), u.size(), 0, stream());
        m_engine->unpack_ghosts(m_ghosts[rank].data(), static_cast<int64_t>(u.size()), m_updates.data());
        m_engine->synchronize();  // the staging buffer is reused by the next rank
    }

    void second_half(LocalState&, bool) { m_engine->second_half_step(); }

    SimState owned_state(const LocalState&) const {
        SimState state;
        if (m_engine) m_engine->store_slot(0, state.particles, state.rows, /*keep_ghost_partners=*/true);
        return state;
    }

    Observation observe(const LocalState&) const { return m_engine ? m_engine->observe(0) : Observation{}; }

    void set_baffle(LocalState&, bool closed) {
        if (m_engine) m_engine->set_baffle(0, closed);
    }

private:
    cudaStream_t stream() const { return m_engine->stream(); }

    /// Local indices to device indices (the particles' ids), uploaded.
    void to_device_ids(const LocalState& s, const std::vector<int32_t>& local,
                       cuda::DeviceBuffer<int32_t>& out) {
        m_ids.resize(local.size());
        for (std::size_t k = 0; k < local.size(); ++k) m_ids[k] = static_cast<int32_t>(s.p.id[local[k]]);
        out.resize(m_ids.size());
        out.upload(m_ids.data(), m_ids.size(), 0, stream());
    }

    SimParams m_params;
    std::unique_ptr<cuda::DeviceEngine<FS>> m_engine;
    std::vector<cuda::DeviceBuffer<int32_t>> m_send, m_ghosts;  ///< device indices per rank
    cuda::DeviceBuffer<Update> m_updates;
    cuda::PinnedBuffer<Update> m_staging;
    std::vector<int32_t> m_ids;
};

}  // namespace

std::unique_ptr<DecomposedBackend> make_decomposed_cuda_backend(const Features& features,
                                                                const SimParams& params,
                                                                const Comm& comm,
                                                                const OwnershipMap& map,
                                                                int rebalance_every) {
    return make_decomposed_backend_of<CudaLocal>("cuda-decomposed", features, params, comm, map,
                                                 rebalance_every);
}

}  // namespace hopper
