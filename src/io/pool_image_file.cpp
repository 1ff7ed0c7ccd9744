#include "io/pool_image_file.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5_handle.hpp"

namespace hopper {

namespace {
constexpr int64_t kPoolImageFormat = 2;  ///< 2: compact rows, compressed buffers
}

void write_pool_image(const std::string& path, const std::string& fingerprint,
                      const PoolImage& image) {
    const std::string tmp = path + ".tmp";
    {
        H5Handle f = h5_create_file(tmp);
        h5_write_attribute(f, "format", kPoolImageFormat);
        h5_write_string_attribute(f, "fingerprint", fingerprint);
        h5_write_string_attribute(f, "pool", image.pool);
        std::vector<int64_t> configuration, replica;
        std::vector<double> wall;
        for (const PoolImage::Slot& s : image.slots) {
            configuration.push_back(s.configuration);
            replica.push_back(s.replica);
            wall.push_back(s.wall_seconds);
        }
        H5Handle slots = h5_open_or_create_group(f, "slots");
        h5_write(slots, "configuration", configuration);
        h5_write(slots, "replica", replica);
        h5_write(slots, "wall_seconds", wall);
        H5Handle replicas = h5_open_or_create_group(f, "replicas");
        h5_write_attribute(replicas, "count", static_cast<int64_t>(image.replicas.size()));
        for (std::size_t k = 0; k < image.replicas.size(); ++k) {
            H5Handle g = h5_open_or_create_group(replicas, std::to_string(k));
            write_replica_snapshot(g, image.replicas[k]);
        }
        H5Handle device = h5_open_or_create_group(f, "device");
        for (const auto& [name, bytes] : image.device) h5_write_compressed_bytes(device, name, bytes);
    }
    std::filesystem::rename(tmp, path);
}

std::optional<PoolImage> read_pool_image(const std::string& path, const std::string& fingerprint,
                                         std::string& why) {
    why.clear();
    if (!std::filesystem::exists(path)) return std::nullopt;
    H5Handle f = h5_open_file(path, false);
    if (h5_read_int_attribute(f, "format") != kPoolImageFormat) {
        why = "it was written by another version of hopper";
        return std::nullopt;
    }
    if (h5_read_string_attribute(f, "fingerprint") != fingerprint) {
        why = "it was written by another study, backend or pool size";
        return std::nullopt;
    }
    PoolImage image;
    image.pool = h5_read_string_attribute(f, "pool");
    H5Handle slots(H5Gopen2(f, "slots", H5P_DEFAULT), "slots");
    const std::vector<int64_t> configuration = h5_read_ints(slots, "configuration");
    const std::vector<int64_t> replica = h5_read_ints(slots, "replica");
    const std::vector<double> wall = h5_read_doubles(slots, "wall_seconds");
    if (replica.size() != configuration.size() || wall.size() != configuration.size())
        throw RunError(path + " is damaged: its slot table is incomplete");
    for (std::size_t s = 0; s < configuration.size(); ++s)
        image.slots.push_back({configuration[s], replica[s], wall[s]});
    H5Handle replicas(H5Gopen2(f, "replicas", H5P_DEFAULT), "replicas");
    const int64_t count = h5_read_int_attribute(replicas, "count");
    for (int64_t k = 0; k < count; ++k) {
        H5Handle g(H5Gopen2(replicas, std::to_string(k).c_str(), H5P_DEFAULT), "replica group");
        image.replicas.push_back(read_replica_snapshot(g, path));
    }
    H5Handle device(H5Gopen2(f, "device", H5P_DEFAULT), "device");
    H5G_info_t info;
    h5_check(H5Gget_info(device, &info), "reading " + path);
    for (hsize_t k = 0; k < info.nlinks; ++k) {
        char name[256];
        H5Lget_name_by_idx(device, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
        image.device.emplace_back(name, h5_read_raw_bytes(device, name));
    }
    return image;
}

}  // namespace hopper
