#pragma once
#include <cstring>
#include <vector>

namespace hopper {

/// Plain records to bytes and back (what travels between ranks).
template <class T>
std::vector<char> to_bytes(const std::vector<T>& v) {
    std::vector<char> b(v.size() * sizeof(T));
    if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
    return b;
}

template <class T>
std::vector<T> from_bytes(const std::vector<char>& b) {
    std::vector<T> v(b.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), b.data(), v.size() * sizeof(T));
    return v;
}

}  // namespace hopper
