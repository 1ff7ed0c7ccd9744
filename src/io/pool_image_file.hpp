#pragma once
#include <optional>
#include <string>

#include "sim/pool_image.hpp"

namespace hopper {

/// The replicas in flight of a suspended study (`<results>.rank<k>.inflight.h5`): a PoolImage
/// with the fingerprint of the study and pool that wrote it. Written to a temporary file and
/// renamed, so it is either absent or complete.
void write_pool_image(const std::string& path, const std::string& fingerprint,
                      const PoolImage& image);

/// The image at `path` if it exists and carries `fingerprint`; otherwise nothing, with the
/// reason in `why` (empty when there is no file).
std::optional<PoolImage> read_pool_image(const std::string& path, const std::string& fingerprint,
                                         std::string& why);

}  // namespace hopper
