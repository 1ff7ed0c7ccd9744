#pragma once
#include <cstddef>
#include <cstdint>

namespace hopper {

/// FNV-1a, 64 bits, of n bytes, continuing from h: checksums and fingerprints (a study's
/// journal records, the content of a scene's pack file).
inline uint64_t fnv1a(const void* data, std::size_t n, uint64_t h = 1469598103934665603ull) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

}  // namespace hopper
