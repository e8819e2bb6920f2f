// Decompression of bag chunks: zstd and LZ4 frames (MCAP's "zstd" and "lz4",
// ROS 1's "lz4"), bzip2 (ROS 1's "bz2"), through Debian's libzstd, liblz4 and
// libbz2 when the build found them. Pure code over memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core::bag {

enum class Codec { none, zstd, lz4_frame, bzip2 };

// Whether this build can decompress the codec.
bool codec_available(Codec c);
// "zstd", "lz4", "bz2" or "none".
const char *codec_name(Codec c);

// Decompresses n bytes into out (resized to exactly `expected` bytes, its
// capacity kept across calls). Throws Error(bad_data) with `what` ("chunk at
// offset 1234") when the data is corrupt or does not decompress to exactly
// `expected` bytes, Error(unsupported) when the build lacks the codec.
void decompress(Codec c, const std::uint8_t *data, std::size_t n, std::uint64_t expected, std::vector<std::uint8_t> &out,
                const std::string &what);

} // namespace gyrf::core::bag
