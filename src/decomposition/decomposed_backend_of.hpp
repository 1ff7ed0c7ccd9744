#pragma once
#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <cstring>
#include <numeric>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/bytes.hpp"
#include "decomposition/decomposed_backend.hpp"
#include "decomposition/halo_plan.hpp"
#include "decomposition/local_state.hpp"
#include "physics/particle_step.hpp"
#include "state/contact_rows_builder.hpp"
#include "state/particle_record.hpp"

namespace hopper {

/// The host side of one rank of a domain decomposition (src/decomposition/README.md),
/// whichever backend steps the particles. The local state holds this rank's owned particles
/// and its ghosts together, in id order, so index order is id order, rows are sorted by partner
/// id and pairs are oriented by id as on one rank: a pair across a boundary is evaluated on
/// both sides with the same inputs, and its two history copies stay exact mirrors. At each
/// neighbour rebuild (decided from the global largest displacement) particles migrate to
/// their new owners with their wall histories and contact rows, and the ghosts are
/// re-planned; between rebuilds the ghosts' positions, velocities, spins and flags are
/// refreshed every step. Results are bit for bit those of one rank.
///
/// `Local` steps the local state: the CPU's loops work on it in place
/// (src/cpu/decomposed_cpu_backend.cpp); the GPU's copy lives on the device between rebuilds
/// (cuda/decomposed_cuda_backend.cpp). It provides: upload (after each rebuild), first_half
/// (kick and drift of the owned particles), pack / unpack (ghost refreshes for one rank),
/// second_half (forces and the second kick), owned_state (the owned particles with their
/// rows, ghost partners kept by id with partner index -1), observe and set_baffle.
template <class FS, class Local>
class DecomposedBackendOf final : public DecomposedBackend {
public:
    DecomposedBackendOf(std::string name, const SimParams& params, const Comm& comm,
                        OwnershipMap map, int rebalance_every)
        : m_name(std::move(name)), m_params(params), m_comm(comm), m_map(std::move(map)),
          m_rebalance_every(rebalance_every), m_engine(params) {}

    std::string name() const override { return m_name; }

    /// Particles and contacts held now (the GPU's at the last rebuild).
    DecompositionStats stats() const override {
        DecompositionStats st = m_stats;
        st.owned = st.ghosts = st.contacts = 0;
        const LocalState& s = m_state;
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            if (!s.p.active[i]) continue;
            if (s.owned[i]) {
                ++st.owned;
                st.contacts += s.rows.row_start[i + 1] - s.rows.row_start[i];
            } else {
                ++st.ghosts;
            }
        }
        return st;
    }

    /// Each rank passes its part of the state, possibly with particles that every rank passes
    /// alike (a new pour layer): every particle goes to the owner of its cell, and copies of
    /// one particle arriving from several ranks are kept once.
    void load(const SimState& state) override {
        const ParticleStore& p = state.particles;
        const int R = m_comm.size();
        std::vector<std::vector<ParticleRecord>> out(R);
        std::vector<std::vector<RowEntry>> out_rows(R);
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!p.active[i]) continue;
            const int dest = m_map.owner_of(p.position[i]);
            ParticleRecord r = pack_particle(p, i);
            r.row_length = 0;
            if (state.rows.rows() > i) {
                for (int64_t k = state.rows.row_start[i]; k < state.rows.row_start[i + 1]; ++k) {
                    out_rows[dest].push_back(
                        {state.rows.partner_id[k],
                         FS::kFriction && !state.rows.history.empty() ? state.rows.history[k] : Vec3{}});
                    ++r.row_length;
                }
            }
            out[dest].push_back(r);
        }
        receive_migrants(out, out_rows, /*drop_copies=*/true);
    }

    /// This rank's owned particles (with their rows).
    void store(SimState& state) const override { state = m_engine.owned_state(m_state); }

    void set_baffle(bool closed) override {
        m_engine.set_baffle(m_state, closed);
        m_baffle_closed = closed;
    }

    void advance(int64_t steps, StepCounters& c) override {
        for (int64_t s = 0; s < steps; ++s) step(c);
    }

    Observation observe() const override { return m_engine.observe(m_state); }

private:
    using Clock = std::chrono::steady_clock;
    /// A ghost as received at a rebuild: its record, the rank it came from, its position in
    /// that rank's list.
    struct Ghost {
        using Record = GhostRecord<FS::kFriction>;
        Record g;
        int from;
        int32_t at;
    };
    static double since(Clock::time_point t0) {
        return std::chrono::duration<double>(Clock::now() - t0).count();
    }

    void step(StepCounters& c) {
        const auto t0 = Clock::now();
        const FirstHalfStep first = m_engine.first_half(m_state);
        c.end_step(m_comm.sum(first.exits));
        if (needs_rebuild(m_comm.max(first.max_disp2), m_params.skin)) {
            const auto m0 = Clock::now();
            rebuild();
            m_stats.migration_seconds += since(m0);
            ++m_stats.rebuilds;
            ++c.rebuilds;
        } else {
            const auto h0 = Clock::now();
            refresh_ghosts();
            m_stats.halo_seconds += since(h0);
        }
        m_engine.second_half(m_state, m_baffle_closed);
        m_stats.step_seconds += since(t0);
        ++m_stats.steps;
    }

    /// New boundaries from the measured cost (particles + listed contacts per coarse cell, summed
    /// over the ranks), by the same method as the current map. Ownership never changes a result.
    void rebalance(const SimState& owned) {
        const CoarseGrid& g = m_map.grid;
        std::vector<double> cost(g.cells(), 0.0);
        const ParticleStore& p = owned.particles;
        for (std::size_t i = 0; i < p.size(); ++i)
            cost[g.cell_of(p.position[i])] += 1 + double(owned.rows.row_start[i + 1] - owned.rows.row_start[i]);
        m_comm.sum(cost);
        m_map = m_map.method == "graph" ? make_graph_map(g, cost, m_comm.size())
                                        : make_slab_map(g, cost, m_comm.size());
        ++m_stats.rebalances;
    }

    /// Migration: every owned particle goes to the owner of its cell with its row; removed
    /// particles are dropped wherever they are.
    void rebuild() {
        const SimState owned = m_engine.owned_state(m_state);
        if (m_rebalance_every > 0 && ++m_rebuilds_since_balance >= m_rebalance_every) {
            rebalance(owned);
            m_rebuilds_since_balance = 0;
        }
        const ParticleStore& p = owned.particles;
        const ContactRows& rows = owned.rows;
        const int R = m_comm.size();
        std::vector<std::vector<ParticleRecord>> out(R);
        std::vector<std::vector<RowEntry>> out_rows(R);
        for (std::size_t i = 0; i < p.size(); ++i) {
            const int dest = m_map.owner_of(p.position[i]);
            ParticleRecord r = pack_particle(p, i);
            r.row_length = static_cast<int32_t>(rows.row_start[i + 1] - rows.row_start[i]);
            if (dest != m_comm.rank()) {
                ++m_stats.migrants;
                m_stats.rebuild_bytes += sizeof(ParticleRecord) + r.row_length * sizeof(RowEntry);
            }
            for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k)
                out_rows[dest].push_back({rows.partner_id[k], FS::kFriction ? rows.history[k] : Vec3{}});
            out[dest].push_back(r);
        }
        receive_migrants(out, out_rows, /*drop_copies=*/false);
    }

    /// Sends out[r] (with their row entries) to rank r and settles what arrives here.
    void receive_migrants(const std::vector<std::vector<ParticleRecord>>& out,
                          const std::vector<std::vector<RowEntry>>& out_rows, bool drop_copies) {
        const int R = m_comm.size();
        std::vector<std::vector<char>> send(R), send_rows(R);
        for (int r = 0; r < R; ++r) {
            send[r] = to_bytes(out[r]);
            send_rows[r] = to_bytes(out_rows[r]);
        }
        const auto got = m_comm.exchange(send);
        const auto got_rows = m_comm.exchange(send_rows);
        std::vector<ParticleRecord> mine;
        std::vector<RowEntry> entries;
        std::unordered_set<int64_t> seen;
        for (int r = 0; r < R; ++r) {
            const auto recs = from_bytes<ParticleRecord>(got[r]);
            const auto rows = from_bytes<RowEntry>(got_rows[r]);
            std::size_t e = 0;
            for (const ParticleRecord& m : recs) {
                const bool copy = drop_copies && seen.count(m.id) > 0;
                if (!copy) {
                    mine.push_back(m);
                    entries.insert(entries.end(), rows.begin() + e, rows.begin() + e + m.row_length);
                    if (drop_copies) seen.insert(m.id);
                }
                e += m.row_length;
            }
        }
        settle_particles(std::move(mine), std::move(entries));
    }

    /// Makes `mine` (records with their row entries, in the order received) the owned set,
    /// fetches the ghosts and builds the rows, histories carried over by partner id.
    void settle_particles(std::vector<ParticleRecord> mine, std::vector<RowEntry> entries) {
        // rows of each record, then everything in id order
        std::vector<int64_t> first(mine.size() + 1, 0);
        for (std::size_t k = 0; k < mine.size(); ++k) first[k + 1] = first[k] + mine[k].row_length;
        std::vector<std::size_t> order(mine.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return mine[a].id < mine[b].id; });

        // ghosts from the other ranks, planned from the owned positions
        std::vector<Vec3> owned_x;
        for (std::size_t k : order) owned_x.push_back(mine[k].position[0]);
        const HaloPlan plan = plan_halo(m_map, m_comm.rank(), owned_x, std::vector<uint8_t>(owned_x.size(), 1));
        const int R = m_comm.size();
        std::vector<std::vector<char>> send(R);
        for (int r = 0; r < R; ++r) {
            std::vector<typename Ghost::Record> g(plan.send[r].size());
            for (std::size_t k = 0; k < g.size(); ++k) {
                const std::size_t at = order[plan.send[r][k]];
                g[k].id = mine[at].id;
                pack_halo(mine[at], 0, 0, g[k].fields);  // a record's fields are arrays of `width`
            }
            send[r] = to_bytes(g);
            m_stats.rebuild_bytes += static_cast<int64_t>(send[r].size());  // never to itself
        }
        const auto got = m_comm.exchange(send);
        std::vector<Ghost> ghosts;
        for (int r = 0; r < R; ++r) {
            const auto recs = from_bytes<typename Ghost::Record>(got[r]);
            for (std::size_t k = 0; k < recs.size(); ++k) ghosts.push_back({recs[k], r, static_cast<int32_t>(k)});
        }
        std::sort(ghosts.begin(), ghosts.end(), [](const Ghost& a, const Ghost& b) { return a.g.id < b.g.id; });

        // the local store: owned and ghosts merged in id order
        ParticleStore p;
        p.rotation = FS::kFriction;
        p.reserve(mine.size() + ghosts.size());
        m_state.owned.clear();
        ContactRows old;  // old rows in the new order (ghosts: none)
        std::vector<int32_t> send_index;  // local index of each owned particle in `order`
        m_state.ghost_slots.assign(R, {});
        std::size_t a = 0, b = 0;
        while (a < order.size() || b < ghosts.size()) {
            const bool take_owned = b == ghosts.size() || (a < order.size() && mine[order[a]].id < ghosts[b].g.id);
            if (take_owned) {
                const ParticleRecord& m = mine[order[a]];
                append_particle(p, m);
                for (int64_t k = first[order[a]]; k < first[order[a] + 1]; ++k) {
                    old.partner.push_back(-1);
                    old.partner_id.push_back(entries[k].partner_id);
                    if constexpr (FS::kFriction) old.history.push_back(entries[k].history);
                }
                send_index.push_back(static_cast<int32_t>(p.size() - 1));
                m_state.owned.push_back(1);
                ++a;
            } else {
                const Ghost& g = ghosts[b];
                p.append(g.g.id, Vec3{}, Vec3{}, Vec3{}, 0, 0, Vec3{});
                unpack_halo(g.g.fields, p, p.size() - 1, 0);
                m_state.ghost_slots[g.from].push_back(static_cast<int32_t>(p.size() - 1));
                m_state.owned.push_back(0);
                ++b;
            }
            old.row_start.push_back(static_cast<int64_t>(old.partner.size()));
        }
        // ghost_slots[r] is in id order, the order rank r sent them in: the refreshes
        // arrive in the same order
        m_state.send.assign(R, {});
        for (int r = 0; r < R; ++r)
            for (int32_t q : plan.send[r]) m_state.send[r].push_back(send_index[q]);
        m_stats.ghosts_sent = static_cast<int64_t>(plan.ghosts_sent());
        m_stats.refresh_bytes = m_stats.ghosts_sent * static_cast<int64_t>(sizeof(GhostUpdate<FS::kFriction>));

        std::vector<int32_t> identity(p.size());
        std::iota(identity.begin(), identity.end(), 0);
        m_state.p = std::move(p);
        ContactRows fresh;
        build_contact_rows(m_state.p, m_params.skin, m_params.max_radius, old, identity, FS::kFriction, fresh);
        m_state.rows = std::move(fresh);
        m_state.reference = m_state.p.position;
        m_engine.upload(m_state, m_baffle_closed);
    }

    /// Positions, velocities, spins and flags of the ghosts, from their owners.
    void refresh_ghosts() {
        const int R = m_comm.size();
        if (R == 1) return;
        std::vector<std::vector<char>> send(R);
        for (int r = 0; r < R; ++r) send[r] = to_bytes(m_engine.pack(m_state, r));
        const auto got = m_comm.exchange(send);
        for (int r = 0; r < R; ++r) m_engine.unpack(m_state, r, from_bytes<GhostUpdate<FS::kFriction>>(got[r]));
    }

    std::string m_name;
    SimParams m_params;
    const Comm& m_comm;
    OwnershipMap m_map;
    LocalState m_state;  ///< owned and ghosts in id order, as of the last rebuild on the GPU
    bool m_baffle_closed = true;
    int m_rebalance_every = 0;  ///< rebuilds between rebalances (0: never)
    int m_rebuilds_since_balance = 0;
    DecompositionStats m_stats;
    mutable Local m_engine;
};

/// The decomposed backend with the `Local` of each feature set (CpuLocal, CudaLocal).
template <template <class> class Local>
std::unique_ptr<DecomposedBackend> make_decomposed_backend_of(const std::string& name,
                                                              const Features& features,
                                                              const SimParams& params, const Comm& comm,
                                                              const OwnershipMap& map, int rebalance_every) {
    return dispatch_features(features, [&](auto fs) -> std::unique_ptr<DecomposedBackend> {
        using FS = decltype(fs);
        return std::make_unique<DecomposedBackendOf<FS, Local<FS>>>(name, params, comm, map, rebalance_every);
    });
}

}  // namespace hopper
