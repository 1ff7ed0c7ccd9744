#include "state/contact_rows_builder.hpp"

#include <algorithm>
#include <cmath>

namespace hopper {

namespace {

/// A uniform grid of cells over the particles' bounding box. Centres are binned by clamping
/// into the grid, which keeps cell adjacency monotone, so no pair within the cutoff is missed.
struct CellGrid {
    Vec3 origin{};
    Real inv_cell = 0;
    int nx = 1, ny = 1, nz = 1;
    std::vector<int32_t> cell_start, cell_particles;

    int coord(Real v, Real o, int n) const {
        const int c = static_cast<int>(std::floor((v - o) * inv_cell));
        return std::clamp(c, 0, n - 1);
    }
    int cell_of(Vec3 p) const {
        return (coord(p.z, origin.z, nz) * ny + coord(p.y, origin.y, ny)) * nx +
               coord(p.x, origin.x, nx);
    }

    void build(const ParticleStore& p, Real cell) {
        Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!p.active[i]) continue;
            const Vec3 x = p.position[i];
            lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
            hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
        }
        if (lo.x > hi.x) lo = hi = Vec3{};
        origin = lo;
        inv_cell = 1 / cell;
        constexpr int kMaxPerAxis = 1024;  // a particle flung far away must not blow up memory
        nx = std::clamp(static_cast<int>((hi.x - lo.x) * inv_cell) + 1, 1, kMaxPerAxis);
        ny = std::clamp(static_cast<int>((hi.y - lo.y) * inv_cell) + 1, 1, kMaxPerAxis);
        nz = std::clamp(static_cast<int>((hi.z - lo.z) * inv_cell) + 1, 1, kMaxPerAxis);
        const std::size_t cells = static_cast<std::size_t>(nx) * ny * nz;
        cell_start.assign(cells + 1, 0);
        std::vector<int32_t> cell_index(p.size(), -1);
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!p.active[i]) continue;
            cell_index[i] = cell_of(p.position[i]);
            ++cell_start[cell_index[i] + 1];
        }
        for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
        cell_particles.resize(cell_start[cells]);
        std::vector<int32_t> fill(cell_start.begin(), cell_start.end() - 1);
        for (std::size_t i = 0; i < p.size(); ++i)
            if (cell_index[i] >= 0) cell_particles[fill[cell_index[i]]++] = static_cast<int32_t>(i);
    }

    /// Calls fn(j) for every active particle j != i within `cutoff_extra` of contact.
    template <class Fn>
    void for_neighbours(const ParticleStore& p, int32_t i, Real skin, Fn&& fn) const {
        const Vec3 x = p.position[i];
        const int cx = coord(x.x, origin.x, nx), cy = coord(x.y, origin.y, ny),
                  cz = coord(x.z, origin.z, nz);
        for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
            for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y)
                for (int xx = std::max(cx - 1, 0); xx <= std::min(cx + 1, nx - 1); ++xx) {
                    const int c = (z * ny + y) * nx + xx;
                    for (int32_t k = cell_start[c]; k < cell_start[c + 1]; ++k) {
                        const int32_t j = cell_particles[k];
                        if (j == i) continue;
                        const Real cut = p.radius[i] + p.radius[j] + skin;
                        if (norm2(p.position[j] - x) < cut * cut) fn(j);
                    }
                }
    }
};

}  // namespace

void build_contact_rows(const ParticleStore& p, Real skin, Real max_radius,
                        const ContactRows& old_rows, const std::vector<int32_t>& old_of_new,
                        bool with_history, ContactRows& rows) {
    const int32_t n = static_cast<int32_t>(p.size());
    CellGrid grid;
    grid.build(p, 2 * max_radius + skin);

    std::vector<int64_t> count(n + 1, 0);
#pragma omp parallel for schedule(static)
    for (int32_t i = 0; i < n; ++i) {
        if (!p.active[i]) continue;
        int64_t c = 0;
        grid.for_neighbours(p, i, skin, [&](int32_t) { ++c; });
        count[i + 1] = c;
    }
    rows.row_start.assign(n + 1, 0);
    for (int32_t i = 0; i < n; ++i) rows.row_start[i + 1] = rows.row_start[i] + count[i + 1];
    const int64_t total = rows.row_start[n];
    rows.partner.resize(total);
    rows.partner_id.resize(total);
    rows.history.assign(with_history ? total : 0, Vec3{});

#pragma omp parallel for schedule(static)
    for (int32_t i = 0; i < n; ++i) {
        if (!p.active[i]) continue;
        int64_t k = rows.row_start[i];
        const int64_t begin = k;
        grid.for_neighbours(p, i, skin, [&](int32_t j) { rows.partner[k++] = j; });
        // the store is ordered by id, so sorting by index sorts by partner id
        std::sort(rows.partner.begin() + begin, rows.partner.begin() + k);
        for (int64_t e = begin; e < k; ++e) rows.partner_id[e] = p.id[rows.partner[e]];
        if (!with_history) continue;
        const int32_t o = i < static_cast<int32_t>(old_of_new.size()) ? old_of_new[i] : -1;
        if (o < 0 || o >= static_cast<int32_t>(old_rows.rows()) || old_rows.history.empty())
            continue;
        // merge two id-sorted lists: the new row and the particle's old row
        int64_t a = old_rows.row_start[o];
        const int64_t a_end = old_rows.row_start[o + 1];
        for (int64_t e = begin; e < k && a < a_end; ++e) {
            while (a < a_end && old_rows.partner_id[a] < rows.partner_id[e]) ++a;
            if (a < a_end && old_rows.partner_id[a] == rows.partner_id[e])
                rows.history[e] = old_rows.history[a];
        }
    }
}

}  // namespace hopper
