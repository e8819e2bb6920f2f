// libFuzzer target: the library's text recording reader (CSV/TSV/whitespace,
// preamble, header, gzip, time stamps) over arbitrary bytes. The first byte
// picks the columns and time column asked for; the rest is the file, handed
// over as a memfd so the reader takes its real path (gzopen, gzread).
// Invariants: no crash, no read outside the input (ASan); a failure is a
// core::Error with a short message (never a cell or a line echoed whole);
// a success has every axis of the same length >= 1, every value finite, one
// time stamp per row, never decreasing (host stamps within a burst may
// repeat), when a time column was asked for.
#include "text/text_recording.hpp"
#include "util/error.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    if (size == 0)
        return 0;
    static const char *const columns[] = {"", "1", "x,y", "0,2", "gx", ""};
    static const char *const times[] = {"", "", "", "t", "0", "t"};
    const unsigned pick = data[0] % 6;
    ++data;
    --size;
    const int fd = memfd_create("fuzz-text", 0);
    if (fd < 0)
        std::abort();
    for (std::size_t off = 0; off < size;) {
        const ssize_t n = write(fd, data + off, size - off);
        if (n <= 0)
            std::abort();
        off += static_cast<std::size_t>(n);
    }
    const std::string path = "/proc/self/fd/" + std::to_string(fd);
    try {
        gyrf::core::text::TextOptions o;
        o.columns = columns[pick];
        o.time_column = times[pick];
        const gyrf::core::text::TextRecording r = gyrf::core::text::read_text_recording(path, o);
        if (r.axes.empty())
            std::abort();
        const std::size_t n = r.axes.front().values.size();
        if (n == 0)
            std::abort();
        for (const auto &a : r.axes) {
            if (a.values.size() != n)
                std::abort();
            for (double v : a.values)
                if (!std::isfinite(v))
                    std::abort();
        }
        if (!r.time_column.empty()) {
            if (r.time_s.size() != n)
                std::abort();
            for (std::size_t k = 1; k < n; ++k)
                if (!(r.time_s[k] >= r.time_s[k - 1]) || !std::isfinite(r.time_s[k]))
                    std::abort();
        }
    } catch (const gyrf::core::Error &e) {
        const std::string m = e.what();
        if (m.empty() || m.size() > 600)
            std::abort();
    }
    close(fd);
    return 0;
}
