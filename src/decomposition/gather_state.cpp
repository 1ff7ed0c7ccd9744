#include "decomposition/gather_state.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "core/bytes.hpp"
#include "state/particle_record.hpp"

namespace hopper {

SimState gather_state(const Comm& comm, const SimState& owned) {
    const ParticleStore& p = owned.particles;
    const ContactRows& rows = owned.rows;
    std::vector<ParticleRecord> recs;
    std::vector<RowEntry> entries;
    for (std::size_t i = 0; i < p.size(); ++i) {
        ParticleRecord r = pack_particle(p, i);
        const bool has_row = rows.rows() > i;
        const int64_t begin = has_row ? rows.row_start[i] : 0, end = has_row ? rows.row_start[i + 1] : 0;
        r.row_length = static_cast<int32_t>(end - begin);
        for (int64_t k = begin; k < end; ++k)
            entries.push_back({rows.partner_id[k], rows.history.empty() ? Vec3{} : rows.history[k]});
        recs.push_back(r);
    }
    int64_t rotation = p.rotation ? 1 : 0;
    rotation = comm.sum(rotation);  // a rank without particles does not know
    // rank order is kept by the gather, so the records and their entries stay aligned
    const auto all = from_bytes<ParticleRecord>(comm.gather(to_bytes(recs)));
    const auto all_entries = from_bytes<RowEntry>(comm.gather(to_bytes(entries)));
    SimState out;
    if (comm.rank() != 0) return out;
    std::vector<int64_t> first(all.size() + 1, 0);
    for (std::size_t k = 0; k < all.size(); ++k) first[k + 1] = first[k] + all[k].row_length;
    std::vector<std::size_t> order(all.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[a].id < all[b].id; });
    out.particles.rotation = rotation > 0;
    std::unordered_map<int64_t, int32_t> index_of;
    for (std::size_t k : order) {
        index_of[all[k].id] = static_cast<int32_t>(out.particles.size());
        append_particle(out.particles, all[k]);
    }
    for (std::size_t k : order) {
        for (int64_t e = first[k]; e < first[k + 1]; ++e) {
            const auto it = index_of.find(all_entries[e].partner_id);
            if (it == index_of.end()) continue;  // partner removed: its history was reset anyway
            out.rows.partner.push_back(it->second);
            out.rows.partner_id.push_back(all_entries[e].partner_id);
            if (out.particles.rotation) out.rows.history.push_back(all_entries[e].history);
        }
        out.rows.row_start.push_back(static_cast<int64_t>(out.rows.partner.size()));
    }
    return out;
}

}  // namespace hopper
