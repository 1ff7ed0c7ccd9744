#pragma once
#include <cstring>
#include <vector>

namespace hopper {

/// Plain records to bytes and back (what travels between ranks; saved engine buffers, as
/// Byte = uint8_t).
template <class Byte = char, class T>
std::vector<Byte> to_bytes(const std::vector<T>& v) {
    static_assert(sizeof(Byte) == 1);
    std::vector<Byte> b(v.size() * sizeof(T));
    if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
    return b;
}

template <class T, class Byte>
std::vector<T> from_bytes(const std::vector<Byte>& b) {
    static_assert(sizeof(Byte) == 1);
    std::vector<T> v(b.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), b.data(), v.size() * sizeof(T));
    return v;
}

}  // namespace hopper
