#pragma once
// The DeviceEngine as named bytes: its buffers listed once, the pool image saved and loaded.
#include "cuda/device_view.cuh"

namespace hopper::cuda {

template <class FS>
template <class Self, class Fn>
void DeviceEngine<FS>::visit_buffers(Self& e, bool with_scratch, Fn&& fn) {
    for_each_field([&](const FieldInfo& f, auto& buffer) { fn(f.name, buffer); }, e.m_p);
    fn("ref", e.m_ref);
    for (int k = 0; k < 2; ++k) {
        const std::string b = std::to_string(k);
        fn("partner" + b, e.m_partner[k]);
        fn("count" + b, e.m_count[k]);
        fn("history" + b, e.m_history[k]);
    }
    fn("key", e.m_key);
    fn("idx", e.m_idx);
    fn("cell_start", e.m_cell_start);
    fn("cell_end", e.m_cell_end);
    fn("id", e.m_id);
    fn("config", e.m_config);
    fn("status", e.m_status);
    fn("accum", e.m_accum);
    fn("control", e.m_control);
    fn("layer_end", e.m_layer_end);
    if (!with_scratch) return;
    fn("key_sorted", e.m_key_sorted);
    fn("idx_sorted", e.m_idx_sorted);
    fn("id_old", e.m_id_old);
    fn("sort_temp", e.m_sort_temp);
    fn("scratch", e.m_scratch);
}

template <class FS>
std::size_t DeviceEngine<FS>::device_bytes() const {
    std::size_t b = 0;
    visit_buffers(*this, true, [&](const std::string&, const auto& buffer) { b += buffer.bytes(); });
    return b;
}

namespace {
/// Buffers a rebuild writes before it reads them: a saved engine need not keep them.
bool rebuilt_each_time(const std::string& name) {
    return name == "key" || name == "idx" || name == "cell_start" || name == "cell_end";
}
/// The two row buffers: only the current one is saved, and only its used entries.
bool row_buffer(const std::string& name) {
    return name.rfind("partner", 0) == 0 || name.rfind("count", 0) == 0 || name.rfind("history", 0) == 0;
}
}  // namespace

template <class FS>
void DeviceEngine<FS>::save_image(Image& out) {
    out.clear();
    visit_buffers(*this, false, [&](const std::string& name, auto& buffer) {
        if (rebuilt_each_time(name) || row_buffer(name)) return;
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
    visit_buffers(*this, false, [&](const std::string& name, auto& buffer) {
        if (rebuilt_each_time(name) || row_buffer(name)) return;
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
