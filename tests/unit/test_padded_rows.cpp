// Padded column-major contact rows (the GPU's layout) packed to their used entries and back,
// as a saved replica pool stores them.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "state/padded_rows.hpp"

using namespace hopper;

TEST(PaddedRows, PackKeepsEachRowsUsedEntriesInOrderAndUnpackRestoresThem) {
    const int width = 4;
    const std::vector<int32_t> count = {2, 0, 4, 1};
    const std::size_t rows = count.size();
    std::vector<int> padded(rows * width, -1);  // -1: padding, never saved
    for (std::size_t i = 0; i < rows; ++i)
        for (int e = 0; e < count[i]; ++e) padded[e * rows + i] = 10 * static_cast<int>(i) + e;
    const std::vector<int> packed = pack_padded_rows(padded, count);
    EXPECT_EQ(packed, (std::vector<int>{0, 1, 20, 21, 22, 23, 30}));
    const std::vector<int> back = unpack_padded_rows(packed, count, width);
    for (std::size_t i = 0; i < rows; ++i)
        for (int e = 0; e < width; ++e)
            EXPECT_EQ(back[e * rows + i], e < count[i] ? padded[e * rows + i] : 0) << i << " " << e;
}

TEST(PaddedRows, CountsThatDoNotMatchTheEntriesAreRefused) {
    EXPECT_THROW(unpack_padded_rows(std::vector<int>{1, 2}, {3}, 4), RunError);
    EXPECT_THROW(unpack_padded_rows(std::vector<int>{1, 2}, {1}, 4), RunError);
    EXPECT_THROW(unpack_padded_rows(std::vector<int>(5, 0), {5}, 4), RunError);
}
