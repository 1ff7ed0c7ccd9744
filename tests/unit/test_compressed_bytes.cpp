// Raw byte images stored compressed in HDF5 (a suspended GPU pool's buffers) come back
// unchanged, whatever their size, and a mostly empty buffer takes little room.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>

#include "io/hdf5_handle.hpp"

using namespace hopper;

TEST(CompressedBytes, ComeBackUnchangedAndSparseOnesShrink) {
    const std::string path = ::testing::TempDir() + "/compressed_bytes.h5";
    std::mt19937_64 rng(5);
    std::vector<std::vector<uint8_t>> buffers;
    for (const std::size_t size : {0u, 3u, 12u, 8u * 300000u}) {
        std::vector<uint8_t> b(size, 0);
        // doubles in the first tenth, zeros after (a pool whose rows are mostly padding)
        for (std::size_t k = 0; k + 8 <= size / 10; k += 8) {
            const double v = std::uniform_real_distribution<double>(-1, 1)(rng);
            std::memcpy(&b[k], &v, 8);
        }
        if (size > 0 && size < 100) b[size - 1] = 0xab;
        buffers.push_back(b);
    }
    {
        H5Handle f = h5_create_file(path);
        for (std::size_t k = 0; k < buffers.size(); ++k)
            h5_write_compressed_bytes(f, "b" + std::to_string(k), buffers[k]);
    }
    H5Handle f = h5_open_file(path, false);
    for (std::size_t k = 0; k < buffers.size(); ++k)
        EXPECT_EQ(h5_read_raw_bytes(f, "b" + std::to_string(k)), buffers[k]) << "buffer " << k;
    EXPECT_LT(std::filesystem::file_size(path), buffers.back().size() / 4)
        << "a buffer nine tenths zeros stored at more than a quarter of its size";
}
