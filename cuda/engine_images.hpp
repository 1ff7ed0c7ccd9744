#pragma once
// The DeviceEngine as named bytes: its buffers listed once, the pool image saved and loaded
// (host code).
#include <cstring>
#include <map>
#include <string>
#include <type_traits>

#include "core/bytes.hpp"
#include "core/error.hpp"
#include "cuda/device_engine.hpp"
#include "state/padded_rows.hpp"

namespace hopper::cuda {

template <class FS>
template <class Self, class Fn>
void DeviceEngine<FS>::visit_buffers(Self& e, bool with_scratch, Fn&& fn) {
    for_each_field([&](const FieldInfo& f, auto& buffer) { fn(f.name, buffer, BufferRole::kKept); }, e.m_p);
    const auto visit = [&](const char* name, BufferRole role, auto& buffers) {
        if (role == BufferRole::kScratch && !with_scratch) return;
        if constexpr (std::is_array_v<std::remove_reference_t<decltype(buffers)>>) {
            for (std::size_t k = 0; k < std::extent_v<std::remove_reference_t<decltype(buffers)>>; ++k)
                fn(name + std::to_string(k), buffers[k], role);
        } else {
            fn(name, buffers, role);
        }
    };
#define HOPPER_VISIT_BUFFER(T, name, copies, role) visit(#name, BufferRole::role, e.m_##name);
    HOPPER_ENGINE_BUFFERS(HOPPER_VISIT_BUFFER)
#undef HOPPER_VISIT_BUFFER
}

template <class FS>
std::size_t DeviceEngine<FS>::device_bytes() const {
    std::size_t b = 0;
    visit_buffers(*this, true, [&](const std::string&, const auto& buffer, BufferRole) { b += buffer.bytes(); });
    return b;
}

template <class FS>
void DeviceEngine<FS>::save_image(Image& out) {
    out.clear();
    // the rows come after, their used entries only; a rebuild writes the rest before reading
    visit_buffers(*this, false, [&](const std::string& name, auto& buffer, BufferRole role) {
        if (role != BufferRole::kKept) return;
        std::vector<uint8_t> bytes(buffer.bytes());
        if (!bytes.empty())
            HOPPER_CUDA_CHECK(cudaMemcpyAsync(bytes.data(), buffer.data(), bytes.size(),
                                              cudaMemcpyDeviceToHost, m_stream));
        out.emplace_back(name, std::move(bytes));
    });
    // the current rows, their used entries only (a tenth to a quarter of the padded bytes)
    Control k;
    m_control.download(&k, 1, 0, m_stream);
    synchronize();
    const int cur = k.parity;
    const std::size_t P = static_cast<std::size_t>(m_total);
    std::vector<int32_t> count(P), partner(P * kMaxRow);
    m_count[cur].download(count.data(), P, 0, m_stream);
    m_partner[cur].download(partner.data(), partner.size(), 0, m_stream);
    std::vector<Vec3> history;
    if constexpr (FS::kFriction) {
        history.resize(P * kMaxRow);
        m_history[cur].download(history.data(), history.size(), 0, m_stream);
    }
    synchronize();
    out.emplace_back("rows_count", to_bytes<uint8_t>(count));
    out.emplace_back("rows_partner", to_bytes<uint8_t>(pack_padded_rows(partner, count)));
    if constexpr (FS::kFriction) out.emplace_back("rows_history", to_bytes<uint8_t>(pack_padded_rows(history, count)));
    std::vector<uint8_t> host(sizeof m_exits_seen);
    std::memcpy(host.data(), &m_exits_seen, sizeof m_exits_seen);
    out.emplace_back("host_exits_seen", std::move(host));
}

template <class FS>
void DeviceEngine<FS>::load_image(const Image& in) {
    std::map<std::string, const std::vector<uint8_t>*> by_name;
    for (const auto& [name, bytes] : in) by_name[name] = &bytes;
    auto find = [&](const std::string& name, std::size_t bytes) -> const std::vector<uint8_t>& {
        const auto it = by_name.find(name);
        if (it == by_name.end() || (bytes != 0 && it->second->size() != bytes))
            throw RunError("the saved replica pool does not fit this one (its buffer '" + name +
                           "' is missing or of another size)");
        return *it->second;
    };
    std::memcpy(&m_exits_seen, find("host_exits_seen", sizeof m_exits_seen).data(), sizeof m_exits_seen);
    // the rows come after, their used entries only; a rebuild writes the rest before reading
    visit_buffers(*this, false, [&](const std::string& name, auto& buffer, BufferRole role) {
        if (role != BufferRole::kKept) return;
        const uint8_t* bytes = find(name, buffer.bytes()).data();
        if (buffer.bytes() > 0)
            HOPPER_CUDA_CHECK(cudaMemcpyAsync(buffer.data(), bytes, buffer.bytes(),
                                              cudaMemcpyHostToDevice, m_stream));
    });
    Control k;
    std::memcpy(&k, find("control", sizeof(Control)).data(), sizeof(Control));
    const int cur = k.parity;
    const std::size_t P = static_cast<std::size_t>(m_total);
    const std::vector<int32_t> count = from_bytes<int32_t>(find("rows_count", P * sizeof(int32_t)));
    const std::vector<int32_t> partner =
        unpack_padded_rows(from_bytes<int32_t>(find("rows_partner", 0)), count, kMaxRow);
    m_count[cur].upload(count.data(), P, 0, m_stream);
    m_partner[cur].upload(partner.data(), partner.size(), 0, m_stream);
    m_count[1 - cur].fill_zero(P, 0, m_stream);  // written by the next rebuild before it is read
    if constexpr (FS::kFriction) {
        const std::vector<Vec3> history =
            unpack_padded_rows(from_bytes<Vec3>(find("rows_history", 0)), count, kMaxRow);
        m_history[cur].upload(history.data(), history.size(), 0, m_stream);
    }
    synchronize();  // the host vectors go out of scope
}

}  // namespace hopper::cuda
