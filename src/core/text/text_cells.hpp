// The cells of a text recording's row, for the text reader
// (text_recording.cpp): delimiter detection, splitting, trimming, number
// parsing (fast_float where built, strtod otherwise) and the fast path of a
// plain numeric row. Read only by text_recording.cpp and the two headers
// beside it.
#pragma once

#include "util/error.hpp"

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

// isspace() of the "C" locale (the tool never sets another), inline: the
// library call per character was a tenth of the reading time.
inline bool is_space(char c)
{
    return c == ' ' || (c >= '\t' && c <= '\r');
}

// Without surrounding white space (a whole line: its quotes are its cells').
inline std::string_view strip_view(std::string_view s)
{
    std::size_t b = 0, e = s.size();
    while (b < e && is_space(s[b]))
        ++b;
    while (e > b && is_space(s[e - 1]))
        --e;
    return s.substr(b, e - b);
}

// A cell without surrounding white space; quoted cells ("gx") lose their quotes.
inline std::string_view trim_view(std::string_view s)
{
    s = strip_view(s);
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"')
        s = s.substr(1, s.size() - 2);
    return s;
}

inline std::string trim(const std::string &s)
{
    return std::string(trim_view(s));
}

// Whole-cell number parse (strtod accepts "nan"/"inf"; the caller rejects them).
inline bool parse_number(const std::string &cell, double &out)
{
    if (cell.empty())
        return false;
    const char *begin = cell.c_str();
    char *end = nullptr;
    errno = 0;
    out = std::strtod(begin, &end);
    return end != begin && *end == '\0';
}

enum class Delim { comma, tab, semicolon, whitespace };

inline Delim detect_delimiter(const std::string &line)
{
    if (line.find(',') != std::string::npos)
        return Delim::comma;
    if (line.find('\t') != std::string::npos)
        return Delim::tab;
    if (line.find(';') != std::string::npos)
        return Delim::semicolon;
    return Delim::whitespace;
}

// The fields of a row: runs of non-space for white space, else the cells
// between separators, trimmed and unquoted. Views into line, into `cells`
// (cleared first; its capacity is reused, so a row allocates nothing).
inline void split_views(std::string_view line, Delim d, std::vector<std::string_view> &cells)
{
    cells.clear();
    if (d == Delim::whitespace) {
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && is_space(line[i]))
                ++i;
            if (i >= line.size())
                break;
            std::size_t j = i;
            while (j < line.size() && !is_space(line[j]))
                ++j;
            cells.push_back(trim_view(line.substr(i, j - i)));
            i = j;
        }
        return;
    }
    const char c = d == Delim::comma ? ',' : d == Delim::tab ? '\t' : ';';
    std::size_t start = 0;
    for (;;) {
        const std::size_t pos = line.find(c, start);
        cells.push_back(trim_view(line.substr(start, pos == std::string_view::npos ? std::string_view::npos : pos - start)));
        if (pos == std::string_view::npos)
            break;
        start = pos + 1;
    }
}

inline std::vector<std::string> split(const std::string &line, Delim d)
{
    std::vector<std::string_view> views;
    split_views(line, d, views);
    return std::vector<std::string>(views.begin(), views.end());
}

// The fields of a data row as views into the line, with the same trimming,
// unquoting and splitting as split(), but without allocating: the common
// case of every row after the first. Returns false when the line is unusual
// (a cell that does not parse as a plain finite number, too few fields):
// the caller then takes the general path, whose messages name the fault.
class FastRow {
public:
    bool parse(std::string_view line, Delim d, const std::vector<std::size_t> &wanted_index, std::size_t needed)
    {
        split_views(line, d, cells_);
        if (cells_.size() < needed)
            return false;
        values_.resize(wanted_index.size());
        for (std::size_t k = 0; k < wanted_index.size(); ++k)
            if (!number(cells_[wanted_index[k]], values_[k]))
                return false;
        return true;
    }
    double value(std::size_t k) const { return values_[k]; }

    // The same rows, scanned in place: each field up to the last one needed is
    // skipped or, where wanted, parsed by fast_float where it starts, and must
    // then end (after spaces) at the separator or the end of the row. False on
    // anything else (a quote, a '+', a column asked for twice): parse() and
    // the general path take those. Splitting every row into views first was
    // a third of the parsing time.
    bool parse_direct(std::string_view line, Delim d, const std::vector<std::size_t> &wanted_index, std::size_t needed)
    {
#ifdef GYRF_HAVE_FAST_FLOAT
        if (slot_of_.size() != needed || slot_index_.size() != wanted_index.size() ||
            !std::equal(slot_index_.begin(), slot_index_.end(), wanted_index.begin())) {
            slot_index_ = wanted_index;
            slot_of_.assign(needed, -1);
            direct_ = true;
            for (std::size_t k = 0; k < wanted_index.size(); ++k) {
                direct_ = direct_ && slot_of_[wanted_index[k]] < 0;
                slot_of_[wanted_index[k]] = static_cast<int>(k);
            }
        }
        if (!direct_)
            return false;
        values_.resize(wanted_index.size());
        const char *p = line.data(), *const end = p + line.size();
        const char sep = d == Delim::comma ? ',' : d == Delim::tab ? '\t' : d == Delim::semicolon ? ';' : ' ';
        const bool by_space = d == Delim::whitespace;
        for (std::size_t i = 0; i < needed; ++i) {
            while (p < end && is_space(*p) && (by_space || *p != sep))
                ++p;
            const int slot = slot_of_[i];
            if (slot >= 0) {
                if (p == end)
                    return false;
                double v = 0.0;
                const auto r = fast_float::from_chars(p, end, v);
                if (r.ec != std::errc() || !std::isfinite(v))
                    return false;
                values_[static_cast<std::size_t>(slot)] = v;
                p = r.ptr;
                while (p < end && is_space(*p) && !(*p == sep && !by_space))
                    ++p;
                if (by_space ? (p < end && p == r.ptr) : (p < end && *p != sep))
                    return false;
            } else if (by_space) {
                if (p == end)
                    return false;
                while (p < end && !is_space(*p))
                    ++p;
            } else {
                const void *next = std::memchr(p, sep, static_cast<std::size_t>(end - p));
                p = next ? static_cast<const char *>(next) : end;
            }
            if (!by_space && i + 1 < needed) {
                if (p == end)
                    return false; // too few fields
                ++p;               // past the separator
            }
        }
        return true;
#else
        (void)line, (void)d, (void)wanted_index, (void)needed;
        return false;
#endif
    }

private:
    std::vector<int> slot_of_;          // field -> its place in values_, -1 unwanted
    std::vector<std::size_t> slot_index_;
    bool direct_ = false;

    // A whole cell as a finite double, correctly rounded as strtod would
    // (fast_float where it is available: a Debian header-only library, several
    // times strtod's speed); anything else (hex, a leading '+', inf, nan,
    // junk) goes to the general path.
    static bool number(std::string_view s, double &out)
    {
        if (s.empty())
            return false;
#ifdef GYRF_HAVE_FAST_FLOAT
        const auto r = fast_float::from_chars(s.data(), s.data() + s.size(), out);
        return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
#else
        char buf[64];
        if (s.size() >= sizeof buf)
            return false;
        std::memcpy(buf, s.data(), s.size());
        buf[s.size()] = '\0';
        char *end = nullptr;
        out = std::strtod(buf, &end);
        return end == buf + s.size() && std::isfinite(out);
#endif
    }
    std::vector<std::string_view> cells_;
    std::vector<double> values_;
};

// Longest line read (a text recording's rows are under 1 kB; a file that
// is one giant line is not a recording and must not take the memory).
constexpr std::size_t kMaxLine = 1 << 20;

// Text of a cell or line for a message: at most 40 characters.
inline std::string quoted(const std::string &text)
{
    return "\"" + (text.size() > 40 ? text.substr(0, 40) + "..." : text) + "\"";
}

// Line reader over zlib (reads plain and gzip files alike): its own
// buffer over gzread, so that a NUL byte, an over-long line and a gzip
// stream cut short are each seen and named (gzgets hides all three).

} // namespace gyrf::core::text
