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

// What one pass over a file may inflate, because a few kilobytes of bz2 or
// zstd can claim gigabytes: a chunk at most kMaxChunk bytes, and the whole
// pass at most kPassBase plus kPassRatio times the file's size (the file's
// ratio). No ratio per chunk: a chunk of zeros (a capped camera) compresses
// thousands-fold and is harmless while the pass stays in budget. Real bags
// are far inside (IMU chunks compress 2-10 fold). Stated in docs/bags.md.
constexpr std::uint64_t kMaxChunk = std::uint64_t{256} << 20;
constexpr std::uint64_t kPassBase = std::uint64_t{256} << 20;
constexpr std::uint64_t kPassRatio = 128;

class InflateBudget {
public:
    explicit InflateBudget(std::uint64_t file_bytes);
    // Counts `bytes` about to be inflated; throws Error(bad_data) with `what`
    // and both figures when the pass would exceed its budget.
    void charge(std::uint64_t bytes, const std::string &what);

private:
    std::uint64_t used_ = 0, limit_;
};

// Decompresses n bytes into out (resized to exactly `expected` bytes, its
// capacity kept across calls). Throws Error(bad_data) with `what` ("chunk at
// offset 1234") when the data is corrupt or does not decompress to exactly
// `expected` bytes, Error(unsupported) when the build lacks the codec.
// The chunk limits above are checked before anything is allocated, then
// the budget is charged (budget may be null: no pass limit).
void decompress(Codec c, const std::uint8_t *data, std::size_t n, std::uint64_t expected, std::vector<std::uint8_t> &out,
                const std::string &what, InflateBudget *budget);

} // namespace gyrf::core::bag
