// The line-by-line reader of a text recording (plain, gzip or stdin), for
// the preamble, the header and the first data row, and for streams the block
// pipeline does not read (input.cpp).
#pragma once

#include "text_cells.hpp"

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <unistd.h>
#include <vector>

#ifdef GYRF_HAVE_FAST_FLOAT
#include <fast_float/fast_float.h>
#endif

namespace gyrf::core::text {

class LineReader {
public:
    explicit LineReader(const std::string &path) : path_(path), buf_(1 << 16)
    {
        if (path == "-") {
            const int fd = dup(STDIN_FILENO);
            file_ = fd >= 0 ? gzdopen(fd, "rb") : nullptr;
        } else {
            errno = 0;
            file_ = gzopen(path.c_str(), "rb");
        }
        if (!file_)
            fail(ErrorKind::io, path + ": cannot open: " + (errno ? std::strerror(errno) : "out of memory"));
    }
    ~LineReader()
    {
        if (file_)
            gzclose(file_);
    }
    LineReader(const LineReader &) = delete;
    LineReader &operator=(const LineReader &) = delete;

    // Next line without its end-of-line characters; false at end of file. A
    // UTF-8 byte-order mark at the start of the file is skipped. A gzip
    // stream that ends early (a recorder killed mid-write) ends the file at
    // its last complete line, with a note (truncated_note()).
    bool next(std::string &line)
    {
        line.clear();
        bool any = false;
        for (;;) {
            if (pos_ == len_ && !refill()) {
                if (!any || truncated_) // nothing, or a partial row of a stream cut short
                    return false;
                break; // a last line without a newline
            }
            any = true;
            const char *start = buf_.data() + pos_;
            const void *nl = std::memchr(start, '\n', len_ - pos_);
            const std::size_t take = nl ? static_cast<std::size_t>(static_cast<const char *>(nl) - start) : len_ - pos_;
            if (std::memchr(start, '\0', take))
                fail(ErrorKind::bad_data, path_ + ":" + std::to_string(number_ + 1) + ": a NUL byte in the line (binary data?)");
            if (line.size() + take > kMaxLine)
                fail(ErrorKind::bad_data, path_ + ":" + std::to_string(number_ + 1) + ": line longer than 1 MiB (not a text recording?)");
            line.append(start, take);
            pos_ += take;
            if (nl) {
                ++pos_;
                break;
            }
        }
        while (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (number_ == 0 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
            line.erase(0, 3);
        ++number_;
        return true;
    }
    std::size_t number() const { return number_; }
    // The warning of a gzip stream cut short during line reading ("" none).
    const std::string &truncated_note() const { return truncated_note_; }

    // Uncompressed bytes consumed so far, and an estimate of the whole
    // file's (the size of a plain file; a gzip file's ISIZE trailer, the
    // length mod 2^32, when it is plausible; 0 when unknown, e.g. stdin):
    // enough to reserve the sample arrays once instead of growing them.
    std::size_t consumed() const
    {
        const z_off_t at = gztell(file_);
        return at > 0 ? static_cast<std::size_t>(at) - (len_ - pos_) : 0;
    }
    std::size_t size_hint() const
    {
        struct stat st {};
        if (path_ == "-" || stat(path_.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
            return 0;
        const auto size = static_cast<std::size_t>(st.st_size);
        if (gzdirect(file_))
            return size;
        std::FILE *f = std::fopen(path_.c_str(), "rb");
        if (!f)
            return 0;
        unsigned char trailer[4] = {};
        const bool ok = std::fseek(f, -4, SEEK_END) == 0 && std::fread(trailer, 1, 4, f) == 4;
        std::fclose(f);
        const std::size_t isize = ok ? (std::size_t{trailer[0]} | std::size_t{trailer[1]} << 8 |
                                        std::size_t{trailer[2]} << 16 | std::size_t{trailer[3]} << 24)
                                     : 0;
        // Smaller than the compressed file: wrapped past 4 GiB. Larger than
        // deflate can expand to (at most 1032:1, RFC 1951's longest match of
        // 258 bytes per 2-bit code, zlib's technical notes): a trailer that
        // is not one (a file cut short ends in deflate data), which would
        // reserve gigabytes for a few bytes.
        constexpr std::size_t kMaxDeflateRatio = 1032;
        return isize >= size && isize / kMaxDeflateRatio <= size ? isize : 0;
    }

    // Whether the file is a regular one (not stdin, a pipe or a device): only
    // then is it read by the block pipeline below, whose reading thread must
    // never wait on a writer after a fault has ended the reading.
    bool regular_file() const
    {
        struct stat st {};
        return path_ != "-" && stat(path_.c_str(), &st) == 0 && S_ISREG(st.st_mode);
    }

    // Bulk reading, after the line-by-line start: the bytes still buffered
    // (handed over once), then raw reads of the (inflated) file.
    std::string take_buffered()
    {
        std::string rest(buf_.data() + pos_, len_ - pos_);
        pos_ = len_;
        return rest;
    }
    // How a bulk read ended.
    struct BulkEnd {
        bool eof = false;       // the file ended (cleanly, or cut short)
        bool truncated = false; // a gzip stream cut short: drop a partial last row, warn
        std::string error;      // a read failure, as "corrupt gzip data (...)"; ends the file
    };
    // Reads up to `want` bytes into dst (fewer only at the end of the file
    // or a fault, which `end` then describes); returns the count.
    std::size_t read_bulk(char *dst, std::size_t want, BulkEnd &end)
    {
        if (eof_) {
            end.eof = true;
            end.truncated = truncated_;
            return 0;
        }
        std::size_t got = 0;
        while (got < want) {
            const auto chunk = static_cast<unsigned>(std::min<std::size_t>(want - got, 1u << 30));
            const int n = gzread(file_, dst + got, chunk);
            if (n > 0) {
                got += static_cast<std::size_t>(n);
                continue;
            }
            eof_ = end.eof = true;
            int err = 0;
            const char *msg = gzerror(file_, &err);
            if (n < 0 || (err != Z_OK && err != Z_STREAM_END)) {
                if (err == Z_BUF_ERROR)
                    truncated_ = end.truncated = true;
                else
                    end.error = err == Z_ERRNO ? std::string(std::strerror(errno))
                                               : "corrupt gzip data (" + std::string(msg) + ")";
            }
            break;
        }
        return got;
    }

private:
    // More bytes into the buffer; false at the end. On a truncated gzip
    // stream the bytes after the last newline are dropped (a partial row).
    bool refill()
    {
        if (eof_)
            return false;
        pos_ = 0;
        const int n = gzread(file_, buf_.data(), static_cast<unsigned>(buf_.size()));
        if (n > 0) {
            len_ = static_cast<std::size_t>(n);
            return true;
        }
        len_ = 0;
        eof_ = true;
        int err = 0;
        const char *msg = gzerror(file_, &err);
        if (n < 0 || (err != Z_OK && err != Z_STREAM_END)) {
            if (err == Z_BUF_ERROR) { // "unexpected end of file": cut short
                truncated_ = true;
                truncated_note_ = path_ + ": the gzip data end early after line " + std::to_string(number_) +
                                  " (a recording cut short?); read up to the last complete line";
                return false;
            }
            fail(ErrorKind::bad_data, path_ + ":" + std::to_string(number_ + 1) + ": " +
                             (err == Z_ERRNO ? std::string(std::strerror(errno)) : "corrupt gzip data (" + std::string(msg) + ")"));
        }
        return false;
    }

    std::string path_;
    gzFile file_ = nullptr;
    std::vector<char> buf_;
    std::size_t pos_ = 0, len_ = 0, number_ = 0;
    bool eof_ = false, truncated_ = false;
    std::string truncated_note_;
};

} // namespace gyrf::core::text
