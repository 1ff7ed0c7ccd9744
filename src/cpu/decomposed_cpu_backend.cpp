#include "cpu/force_loops.hpp"
#include "decomposition/decomposed_backend_of.hpp"

namespace hopper {

namespace {

/// The CPU's loops on a rank's local state, in place (DecomposedBackendOf's `Local`).
template <class FS>
class CpuLocal {
public:
    explicit CpuLocal(const SimParams& params) : m_params(params) {}

    /// After each rebuild: the new rows' half list (the frictionless loop needs none).
    void upload(LocalState& s, bool) {
        if constexpr (FS::kFriction) link_half_list(s.rows, m_half);
    }

    FirstHalfStep first_half(LocalState& s) {
        return kick_drift<FS>(m_params, s.p, s.reference, s.owned.data());
    }

    using Update = GhostUpdate<FS::kFriction>;

    std::vector<Update> pack(const LocalState& s, int rank) const {
        std::vector<Update> out(s.send[rank].size());
        for (std::size_t k = 0; k < out.size(); ++k) pack_halo(s.p, s.send[rank][k], 0, out[k]);
        return out;
    }

    void unpack(LocalState& s, int rank, const std::vector<Update>& u) {
        for (std::size_t k = 0; k < u.size(); ++k) unpack_halo(u[k], s.p, s.ghost_slots[rank][k], 0);
    }

    void second_half(LocalState& s, bool baffle_closed) {
        forces_and_second_kick<FS>(m_params, baffle_closed, s.p, s.rows, m_half, m_pairs, s.owned.data());
    }

    /// The owned particles still in the simulation, with their rows (a ghost partner has
    /// partner index -1 and is known by its id).
    SimState owned_state(const LocalState& s) const {
        SimState state;
        ParticleStore& out = state.particles;
        out.rotation = FS::kFriction;
        const ParticleStore& p = s.p;
        std::vector<int32_t> index_of(p.size(), -1);
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!s.owned[i] || !p.active[i]) continue;
            index_of[i] = static_cast<int32_t>(out.size());
            out.append_from(p, i);
        }
        ContactRows& rows = state.rows;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (index_of[i] < 0) continue;
            for (int64_t k = s.rows.row_start[i]; k < s.rows.row_start[i + 1]; ++k) {
                const int32_t j = s.rows.partner[k];
                rows.partner.push_back(index_of[j]);
                rows.partner_id.push_back(p.id[j]);
                if constexpr (FS::kFriction) rows.history.push_back(s.rows.history[k]);
            }
            rows.row_start.push_back(static_cast<int64_t>(rows.partner.size()));
        }
        return state;
    }

    Observation observe(const LocalState& s) const {
        return observe_particles<FS>(m_params, s.p, s.rows, m_baffle_closed, s.owned.data());
    }

    /// Opening the baffle drops its contacts' histories.
    void set_baffle(LocalState& s, bool closed) {
        if (m_baffle_closed && !closed) drop_baffle_histories<FS>(m_params, s.p);
        m_baffle_closed = closed;
    }

private:
    SimParams m_params;
    HalfList m_half;      ///< the local rows' pairs, each once (derived at each rebuild)
    PairScratch m_pairs;  ///< compute_forces' scratch
    bool m_baffle_closed = true;
};

}  // namespace

OwnershipMap default_slab_map(const SimParams& params, int ranks) {
    const Real ghost = 2 * params.max_radius + params.skin;
    const CoarseGrid grid = make_coarse_grid(params.funnel.cylinder_radius + ghost, params.grid_bottom,
                                             params.grid_top, ghost);
    return make_slab_map(grid, std::vector<double>(grid.cells(), 0.0), ranks);
}

std::unique_ptr<DecomposedBackend> make_decomposed_cpu_backend(const Features& features,
                                                               const SimParams& params,
                                                               const Comm& comm,
                                                               const OwnershipMap& map,
                                                               int rebalance_every) {
    return make_decomposed_backend_of<CpuLocal>("cpu-decomposed", features, params, comm, map,
                                                rebalance_every);
}

}  // namespace hopper
