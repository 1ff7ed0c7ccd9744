// Contact rows: partners within the cutoff, sorted by partner id, history carried by id.
#include <gtest/gtest.h>

#include "state/contact_rows_builder.hpp"

using namespace hopper;

namespace {
ParticleStore line_of_particles(int n, Real spacing) {
    ParticleStore p;
    for (int i = 0; i < n; ++i) p.append(100 + i, {i * spacing, 0, 0}, {}, {}, 5e-4, 1e-6, {});
    return p;
}
}  // namespace

TEST(ContactRows, PartnersWithinTheCutoffSortedById) {
    // spacing 0.9 mm, cutoff r_i + r_j + skin = 1.1 mm: only nearest neighbours are listed
    const ParticleStore p = line_of_particles(6, 0.9e-3);
    ContactRows rows;
    build_contact_rows(p, 1e-4, 5e-4, ContactRows{}, {}, true, rows);
    ASSERT_EQ(rows.rows(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        std::vector<int64_t> ids(rows.partner_id.begin() + rows.row_start[i],
                                 rows.partner_id.begin() + rows.row_start[i + 1]);
        std::vector<int64_t> expected;
        if (i > 0) expected.push_back(100 + i - 1);
        if (i < 5) expected.push_back(100 + i + 1);
        EXPECT_EQ(ids, expected) << "row " << i;
    }
    // a wider skin lists the second neighbours too, still in id order
    build_contact_rows(p, 1e-3, 5e-4, ContactRows{}, {}, true, rows);
    EXPECT_EQ(rows.row_start[3] - rows.row_start[2], 4);
    for (int64_t k = rows.row_start[2] + 1; k < rows.row_start[3]; ++k)
        EXPECT_LT(rows.partner_id[k - 1], rows.partner_id[k]);
}

TEST(ContactRows, HistoryFollowsThePartnerIdThroughCompactionAndRebuild) {
    ParticleStore p = line_of_particles(5, 0.9e-3);
    ContactRows old_rows;
    build_contact_rows(p, 1e-4, 5e-4, ContactRows{}, {}, true, old_rows);
    // tag each pair's history with its ids
    for (std::size_t i = 0; i < 5; ++i)
        for (int64_t k = old_rows.row_start[i]; k < old_rows.row_start[i + 1]; ++k)
            old_rows.history[k] = {Real(p.id[i]), Real(old_rows.partner_id[k]), 1};
    // remove particle 101 (index 1): indices shift, ids stay
    std::vector<uint8_t> keep = {1, 0, 1, 1, 1};
    p.active[1] = 0;
    const std::vector<int32_t> old_of_new = p.compact(keep);
    ASSERT_EQ(old_of_new, (std::vector<int32_t>{0, 2, 3, 4}));
    // move 100 next to 102 so that a new pair appears
    p.position[0] = {1.0e-3, 0, 0};
    ContactRows rows;
    build_contact_rows(p, 1e-4, 5e-4, old_rows, old_of_new, true, rows);
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int64_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k) {
            const Vec3 h = rows.history[k];
            const bool was_pair = std::llabs(p.id[i] - rows.partner_id[k]) == 1;
            if (was_pair) {
                EXPECT_EQ(h.x, Real(p.id[i]));
                EXPECT_EQ(h.y, Real(rows.partner_id[k]));
            } else {
                EXPECT_EQ(norm2(h), 0) << "new pair " << p.id[i] << "-" << rows.partner_id[k];
            }
        }
    // the new pair 100-102 exists
    EXPECT_EQ(rows.partner_id[rows.row_start[0]], 102);
}
