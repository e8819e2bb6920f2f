#include "bag/compression.hpp"

#include "util/error.hpp"

#if GYRF_HAVE_ZSTD
#include <zstd.h>
#endif
#if GYRF_HAVE_LZ4
#include <lz4frame.h>
#endif
#if GYRF_HAVE_BZIP2
#include <bzlib.h>
#endif

#include <climits>
#include <memory>

namespace gyrf::core::bag {

InflateBudget::InflateBudget(std::uint64_t file_bytes)
    : limit_(file_bytes > (UINT64_MAX - kPassBase) / kPassRatio ? UINT64_MAX : kPassBase + kPassRatio * file_bytes)
{
}

void InflateBudget::charge(std::uint64_t bytes, const std::string &what)
{
    if (bytes > limit_ - used_)
        fail(ErrorKind::bad_data, what + ": inflating " + std::to_string(bytes) + " more bytes would pass this file's budget of " +
                                      std::to_string(limit_) + " bytes (" + std::to_string(used_) +
                                      " inflated so far; 256 MiB + 128 times the file's size)");
    used_ += bytes;
}

bool codec_available(Codec c)
{
    switch (c) {
    case Codec::none:
        return true;
    case Codec::zstd:
        return GYRF_HAVE_ZSTD != 0;
    case Codec::lz4_frame:
        return GYRF_HAVE_LZ4 != 0;
    case Codec::bzip2:
        return GYRF_HAVE_BZIP2 != 0;
    }
    return false;
}

const char *codec_name(Codec c)
{
    switch (c) {
    case Codec::zstd:
        return "zstd";
    case Codec::lz4_frame:
        return "lz4";
    case Codec::bzip2:
        return "bz2";
    default:
        return "none";
    }
}

void decompress(Codec c, const std::uint8_t *data, std::size_t n, std::uint64_t expected, std::vector<std::uint8_t> &out,
                const std::string &what, InflateBudget *budget)
{
    if (!codec_available(c))
        fail(ErrorKind::unsupported, what + ": " + codec_name(c) + " compression, and this libgyrf was built without it");
    // The claimed size is allocated before the data can confirm it, so a
    // corrupt claim must not reach the allocator: chunks beyond 256 MiB are
    // refused (writers use kilobytes to a few MiB: rosbag 768 KiB, MCAP
    // writers 1-8 MiB), and so are claims no codec could reach from n bytes
    // (LZ4 expands at most 255-fold; a zstd frame states its size).
    if (expected > kMaxChunk)
        fail(ErrorKind::bad_data, what + ": claims " + std::to_string(expected) + " uncompressed bytes (over 256 MiB)");
    if (budget)
        budget->charge(expected, what);
    if (c == Codec::lz4_frame && expected > 255 * static_cast<std::uint64_t>(n) + 65536)
        fail(ErrorKind::bad_data, what + ": claims " + std::to_string(expected) + " bytes from " + std::to_string(n) +
                                      " bytes of lz4");
#if GYRF_HAVE_ZSTD
    if (c == Codec::zstd) {
        const unsigned long long stated = ZSTD_getFrameContentSize(data, n);
        if (stated == ZSTD_CONTENTSIZE_ERROR)
            fail(ErrorKind::bad_data, what + ": not a zstd frame");
        if (stated != ZSTD_CONTENTSIZE_UNKNOWN && stated != expected)
            fail(ErrorKind::bad_data, what + ": the zstd frame holds " + std::to_string(stated) + " bytes, the record says " +
                                          std::to_string(expected));
    }
#endif
    out.resize(static_cast<std::size_t>(expected));
    auto wrong_size = [&](std::uint64_t got) {
        fail(ErrorKind::bad_data, what + ": " + codec_name(c) + " data decompresses to " + std::to_string(got) +
                                      " bytes, the record says " + std::to_string(expected));
    };
    switch (c) {
    case Codec::none:
        if (n != expected)
            wrong_size(n);
        std::copy(data, data + n, out.begin());
        return;
    case Codec::zstd: {
#if GYRF_HAVE_ZSTD
        const std::size_t got = ZSTD_decompress(out.data(), out.size(), data, n);
        if (ZSTD_isError(got))
            fail(ErrorKind::bad_data, what + ": zstd: " + ZSTD_getErrorName(got));
        if (got != expected)
            wrong_size(got);
#endif
        return;
    }
    case Codec::lz4_frame: {
#if GYRF_HAVE_LZ4
        LZ4F_dctx *raw = nullptr;
        if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION)))
            fail(ErrorKind::numerical, what + ": lz4: cannot create a decompression context");
        const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> dctx(raw, LZ4F_freeDecompressionContext);
        std::size_t in_pos = 0, out_pos = 0;
        for (;;) {
            std::size_t dst = out.size() - out_pos, src = n - in_pos;
            const std::size_t hint = LZ4F_decompress(dctx.get(), out.data() + out_pos, &dst, data + in_pos, &src, nullptr);
            if (LZ4F_isError(hint))
                fail(ErrorKind::bad_data, what + ": lz4: " + LZ4F_getErrorName(hint));
            in_pos += src;
            out_pos += dst;
            if (hint == 0)
                break; // frame complete
            if (src == 0 && dst == 0) {
                if (out_pos == out.size())
                    wrong_size(out_pos + 1); // more output than the record says
                fail(ErrorKind::bad_data, what + ": lz4: frame truncated");
            }
        }
        if (out_pos != expected)
            wrong_size(out_pos);
#endif
        return;
    }
    case Codec::bzip2: {
#if GYRF_HAVE_BZIP2
        if (n > UINT_MAX)
            fail(ErrorKind::bad_data, what + ": bz2 data over 4 GiB");
        unsigned int got = static_cast<unsigned int>(out.size());
        const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char *>(out.data()), &got,
                                                  const_cast<char *>(reinterpret_cast<const char *>(data)),
                                                  static_cast<unsigned int>(n), 0, 0);
        if (rc == BZ_OUTBUFF_FULL)
            wrong_size(expected + 1);
        if (rc != BZ_OK)
            fail(ErrorKind::bad_data, what + ": bz2: corrupt data (code " + std::to_string(rc) + ")");
        if (got != expected)
            wrong_size(got);
#endif
        return;
    }
    }
}

} // namespace gyrf::core::bag
