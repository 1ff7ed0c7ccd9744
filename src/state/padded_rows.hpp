#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace hopper {

/// The GPU keeps contact rows padded and column-major: entry e of row i at e * rows + i, of
/// which count[i] are used. A saved replica pool keeps only the used entries, row after row
/// (about a quarter of the padded bytes for a dense pile); these convert between the two.
template <class T>
std::vector<T> pack_padded_rows(const std::vector<T>& padded, const std::vector<int32_t>& count) {
    const std::size_t rows = count.size();
    std::vector<T> packed;
    for (std::size_t i = 0; i < rows; ++i)
        for (int32_t e = 0; e < count[i]; ++e) packed.push_back(padded.at(e * rows + i));
    return packed;
}

/// The inverse of pack_padded_rows into rows of `width` entries (unused entries are zero).
template <class T>
std::vector<T> unpack_padded_rows(const std::vector<T>& packed, const std::vector<int32_t>& count,
                                  int width) {
    const std::size_t rows = count.size();
    std::vector<T> padded(rows * static_cast<std::size_t>(width), T{});
    std::size_t k = 0;
    for (std::size_t i = 0; i < rows; ++i) {
        if (count[i] < 0 || count[i] > width)
            throw RunError("a saved contact row holds " + std::to_string(count[i]) +
                           " entries; rows hold 0 to " + std::to_string(width));
        for (int32_t e = 0; e < count[i]; ++e) {
            if (k >= packed.size()) throw RunError("the saved contact rows are shorter than their counts");
            padded[e * rows + i] = packed[k++];
        }
    }
    if (k != packed.size()) throw RunError("the saved contact rows are longer than their counts");
    return padded;
}

}  // namespace hopper
