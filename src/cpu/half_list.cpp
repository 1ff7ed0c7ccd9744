#include "cpu/half_list.hpp"

#include <algorithm>
#include <limits>

namespace hopper {

// The cutoff test is symmetric, so build_contact_rows finds every pair in both rows; a row's
// partners are sorted by index, so the pairs it is body a of (partner above it) are its last
// entries.
void link_half_list(const ContactRows& rows, HalfList& half) {
    half.clear();
    const int32_t n = static_cast<int32_t>(rows.rows());
    const int64_t total = rows.row_start[n];
    if (total > std::numeric_limits<int32_t>::max()) return;  // too many for 32-bit slots
    std::vector<int64_t> mirror(total, -1);
    std::vector<int32_t> pair_slot(total, -1);
    std::vector<int64_t> first_pair(n + 1, 0);
#pragma omp parallel for schedule(static)
    for (int32_t i = 0; i < n; ++i) {
        const auto row_end = rows.partner.begin() + rows.row_start[i + 1];
        first_pair[i + 1] = row_end - std::upper_bound(rows.partner.begin() + rows.row_start[i], row_end, i);
    }
    for (int32_t i = 0; i < n; ++i) first_pair[i + 1] += first_pair[i];
    int64_t unmatched = 0;
#pragma omp parallel for schedule(static) reduction(+ : unmatched)
    for (int32_t i = 0; i < n; ++i) {
        int64_t slot = first_pair[i];
        for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k) {
            const int32_t j = rows.partner[k];
            const auto first = rows.partner.begin() + rows.row_start[j];
            const auto last = rows.partner.begin() + rows.row_start[j + 1];
            const auto it = std::lower_bound(first, last, i);
            if (it != last && *it == i) mirror[k] = it - rows.partner.begin();
            else ++unmatched;
            if (j > i) pair_slot[k] = static_cast<int32_t>(slot++);
        }
    }
    if (unmatched > 0) return;
#pragma omp parallel for schedule(static)
    for (int32_t i = 0; i < n; ++i)
        for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k)
            if (rows.partner[k] < i) pair_slot[k] = pair_slot[mirror[k]];
    half.mirror = std::move(mirror);
    half.pair_slot = std::move(pair_slot);
    half.first_pair = std::move(first_pair);
    half.pairs = half.first_pair[n];
}

}  // namespace hopper
