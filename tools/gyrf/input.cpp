#include "input.hpp"
#include "bag_input.hpp"
#include "time_grid.hpp"

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string_view>
#include <system_error>
#include <unistd.h>

#ifdef GYRF_HAVE_FAST_FLOAT
#include <fast_float/fast_float.h>
#endif

namespace gyrf_tool {

namespace {

// isspace() of the "C" locale (the tool never sets another), inline: the
// library call per character was a tenth of the reading time.
inline bool is_space(char c)
{
    return c == ' ' || (c >= '\t' && c <= '\r');
}

// Without surrounding white space; quoted cells ("gx") lose their quotes.
std::string_view trim_view(std::string_view s)
{
    std::size_t b = 0, e = s.size();
    while (b < e && is_space(s[b]))
        ++b;
    while (e > b && is_space(s[e - 1]))
        --e;
    s = s.substr(b, e - b);
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"')
        s = s.substr(1, s.size() - 2);
    return s;
}

std::string trim(const std::string &s)
{
    return std::string(trim_view(s));
}

// Whole-cell number parse (strtod accepts "nan"/"inf"; the caller rejects them).
bool parse_number(const std::string &cell, double &out)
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

Delim detect_delimiter(const std::string &line)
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
void split_views(std::string_view line, Delim d, std::vector<std::string_view> &cells)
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
            cells.push_back(line.substr(i, j - i));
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

std::vector<std::string> split(const std::string &line, Delim d)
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

private:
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
std::string quoted(const std::string &text)
{
    return "\"" + (text.size() > 40 ? text.substr(0, 40) + "..." : text) + "\"";
}

// Line reader over zlib (reads plain and gzip files alike): its own
// buffer over gzread, so that a NUL byte, an over-long line and a gzip
// stream cut short are each seen and named (gzgets hides all three).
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
            throw InputError(path + ": cannot open: " + (errno ? std::strerror(errno) : "out of memory"));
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
    // its last complete line, with a warning on stderr.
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
                throw InputError(path_ + ":" + std::to_string(number_ + 1) + ": a NUL byte in the line (binary data?)");
            if (line.size() + take > kMaxLine)
                throw InputError(path_ + ":" + std::to_string(number_ + 1) + ": line longer than 1 MiB (not a text recording?)");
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
        return isize >= size ? isize : 0; // smaller than the compressed file: wrapped past 4 GiB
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
                std::cerr << "gyrf: warning: " << path_ << ": the gzip data end early after line " << number_
                          << " (a recording cut short?); read up to the last complete line\n";
                return false;
            }
            throw InputError(path_ + ":" + std::to_string(number_ + 1) + ": " +
                             (err == Z_ERRNO ? std::string(std::strerror(errno)) : "corrupt gzip data (" + std::string(msg) + ")"));
        }
        return false;
    }

    std::string path_;
    gzFile file_ = nullptr;
    std::vector<char> buf_;
    std::size_t pos_ = 0, len_ = 0, number_ = 0;
    bool eof_ = false, truncated_ = false;
};

bool is_all_digits(const std::string &s)
{
    return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string lower(std::string s)
{
    for (char &c : s)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

} // namespace

double parse_scale(const std::string &text)
{
    const std::size_t slash = text.find('/');
    double v = 0.0;
    if (slash == std::string::npos) {
        if (!parse_number(trim(text), v) || !std::isfinite(v) || v == 0.0)
            throw InputError("--scale: not a finite non-zero number: \"" + text + "\"");
        return v;
    }
    double num = 0.0, den = 0.0;
    if (!parse_number(trim(text.substr(0, slash)), num) || !parse_number(trim(text.substr(slash + 1)), den) ||
        !std::isfinite(num) || !std::isfinite(den) || den == 0.0 || num == 0.0)
        throw InputError("--scale: not a number or ratio like 1/131: \"" + text + "\"");
    return num / den;
}

namespace {

std::vector<std::string> split_list(const std::string &spec)
{
    std::vector<std::string> out;
    if (spec.empty())
        return out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t pos = spec.find(',', start);
        out.push_back(trim(spec.substr(start, pos == std::string::npos ? std::string::npos : pos - start)));
        if (pos == std::string::npos)
            break;
        start = pos + 1;
    }
    return out;
}

// Rate and gaps from the stamps; a series no one-rate grid explains stops
// reading with the line at fault.
} // namespace

void analyse_time(Recording &r)
{
    if (r.time_s.size() < 2)
        return;
    TimeGrid grid;
    try {
        grid = fit_time_grid(r.time_s);
    } catch (const TimeStampError &e) {
        throw InputError(r.file + ":" + (r.row_name == "line" ? "" : " " + r.row_name + " ") +
                         std::to_string(r.axes[0].lines[e.row]) + ": " + r.time_column + ": " + e.what());
    }
    r.time_rate_hz = 1.0 / grid.period_s;
    r.time_jitter_s = grid.jitter_s;
    r.gap_rows = grid.gaps;
    for (const auto &g : grid.gaps) {
        ++r.gaps;
        r.missing_samples += g.second;
        if (g.second > r.largest_gap) {
            r.largest_gap = g.second;
            r.largest_gap_line = r.axes[0].lines[g.first];
        }
    }
}


Recording read_recording(const std::string &path, const std::string &columns, const std::string &time_column,
                         double scale, const BagChoice &bag)
{
    if (path != "-" && is_bag_path(path)) {
        if (!time_column.empty())
            throw InputError(path + ": --time-column: a bag's samples carry their own stamps (the messages' header stamps)");
        return read_bag_recording(path, columns, scale, bag);
    }
    Recording rec;
    rec.file = path;
    rec.time_column = time_column;
    LineReader reader(path);
    std::string line;
    Delim delim = Delim::comma;
    bool layout_known = false;
    bool preamble_allowed = true;
    std::vector<std::string> header;
    const std::string where = path + ":";
    const std::vector<std::string> wanted = split_list(columns);
    for (const auto &w : wanted)
        if (w.empty())
            throw InputError("--column: empty name in \"" + columns + "\"");
    std::vector<std::size_t> index;     // data columns
    std::size_t time_index = SIZE_MAX;  // time column, if any

    auto find_column = [&](const std::string &name, const char *what) -> std::size_t {
        if (is_all_digits(name)) {
            if (name.size() > 6)
                throw InputError(std::string("--") + (std::string(what) == "column" ? "column" : "time-column") + " " +
                                 name.substr(0, 12) + ": no file has that many columns");
            return static_cast<std::size_t>(std::stoul(name));
        }
        for (std::size_t i = 0; i < header.size(); ++i)
            if (header[i] == name)
                return i;
        // The first 12 names, each cut at 24 bytes: a message, not the header.
        std::string names;
        for (std::size_t i = 0; i < header.size() && i < 12; ++i)
            names += (i ? ", " : "") + (header[i].size() > 24 ? header[i].substr(0, 24) + "..." : header[i]);
        if (header.size() > 12)
            names += ", ... " + std::to_string(header.size()) + " in all";
        throw InputError(where + " no " + what + " named \"" + name.substr(0, 40) + "\"" +
                         (header.empty() ? std::string(" (the file has no header row)") : " (columns: " + names + ")"));
    };
    auto choose_columns = [&](const std::vector<std::string> &first_row, std::size_t line_no) {
        if (!time_column.empty())
            time_index = find_column(time_column, "time column");
        if (wanted.empty()) {
            for (std::size_t i = 0; i < first_row.size(); ++i) {
                double v = 0.0;
                if (i != time_index && parse_number(first_row[i], v)) {
                    index.push_back(i);
                    break;
                }
            }
            if (index.empty())
                throw InputError(where + std::to_string(line_no) + ": no numeric column in the first data row");
        } else {
            for (const auto &w : wanted)
                index.push_back(find_column(w, "column"));
        }
        for (std::size_t i : index) {
            Series s;
            s.file = path;
            s.column_index = i;
            s.column = i < header.size() ? header[i] : "column " + std::to_string(i);
            if (i == time_index)
                throw InputError("--column " + s.column + " is also the --time-column");
            rec.axes.push_back(std::move(s));
        }
    };
    auto cell_value = [&](const std::vector<std::string> &cells, std::size_t i, const std::string &name,
                          std::size_t line_no, double factor) {
        if (i >= cells.size())
            throw InputError(where + std::to_string(line_no) + ": missing column " + std::to_string(i) + " (the row has " +
                             std::to_string(cells.size()) + " field" + (cells.size() == 1 ? "" : "s") + ")");
        const std::string &cell = cells[i];
        double v = 0.0;
        if (cell.empty())
            throw InputError(where + std::to_string(line_no) + ": empty cell in column " + name);
        if (!parse_number(cell, v))
            throw InputError(where + std::to_string(line_no) + ": not a number: " + quoted(cell));
        if (!std::isfinite(v))
            throw InputError(where + std::to_string(line_no) + ": not a finite number: " + quoted(cell));
        const double scaled = v * factor;
        if (!std::isfinite(scaled))
            throw InputError(where + std::to_string(line_no) + ": value overflows after --scale: " + quoted(cell));
        return scaled;
    };
    auto take_row = [&](const std::vector<std::string> &cells, std::size_t line_no) {
        for (auto &s : rec.axes) {
            s.values.push_back(cell_value(cells, s.column_index, s.column, line_no, scale));
            s.lines.push_back(line_no);
        }
        if (time_index != SIZE_MAX)
            rec.time_s.push_back(cell_value(cells, time_index, time_column, line_no, 1.0));
    };

    // After the first rows, the arrays are sized for the whole file from its
    // bytes per row so far (plus 2 %): one allocation instead of doubling,
    // whose copies and page faults were a third of the reading time.
    constexpr std::size_t kRowsBeforeReserve = 4096;
    const std::size_t file_bytes = reader.size_hint();
    auto reserve_rows = [&] {
        const std::size_t used = reader.consumed();
        if (file_bytes == 0 || used == 0 || file_bytes <= used)
            return;
        const double per_row = static_cast<double>(used) / static_cast<double>(rec.axes[0].values.size());
        const double rows = static_cast<double>(file_bytes) / per_row * 1.02 + 64.0;
        if (!(rows < 4e9))
            return;
        for (Series &s : rec.axes)
            s.values.reserve(static_cast<std::size_t>(rows));
        if (time_index != SIZE_MAX)
            rec.time_s.reserve(static_cast<std::size_t>(rows));
    };
    FastRow fast;
    std::vector<std::size_t> fast_index; // the data columns, then the time column
    std::size_t fast_needed = 0;         // fields a row must have
    while (reader.next(line)) {
        const std::size_t line_no = reader.number();
        const std::string_view tv = trim_view(line);
        if (tv.empty() || tv[0] == '#')
            continue;
        if (layout_known && fast.parse(tv, delim, fast_index, fast_needed)) {
            // Every value parsed: stored as take_row would, unless a scaled
            // value overflows (then the general path below says so).
            bool finite = true;
            for (std::size_t k = 0; k < rec.axes.size(); ++k)
                finite = finite && std::isfinite(fast.value(k) * scale);
            if (finite) {
                for (std::size_t k = 0; k < rec.axes.size(); ++k) {
                    rec.axes[k].values.push_back(fast.value(k) * scale);
                    rec.axes[k].lines.push_back(line_no);
                }
                if (time_index != SIZE_MAX)
                    rec.time_s.push_back(fast.value(rec.axes.size()));
                if (rec.axes[0].values.size() == kRowsBeforeReserve)
                    reserve_rows();
                continue;
            }
        }
        const std::string t(tv);
        if (!layout_known) {
            delim = detect_delimiter(t);
            std::vector<std::string> cells = split(t, delim);
            double v0 = 0.0, v1 = 0.0;
            // `key,value` preamble lines come before the header/data (e.g. "Fs,100").
            if (preamble_allowed && cells.size() == 2 && !parse_number(cells[0], v0) && parse_number(cells[1], v1) &&
                delim != Delim::whitespace) {
                rec.preamble[cells[0]] = cells[1];
                const std::string key = lower(cells[0]);
                if (key == "fs" || key == "rate" || key == "rate_hz" || key == "sample_rate" || key == "sampling_frequency")
                    rec.rate_hz = v1;
                continue;
            }
            preamble_allowed = false;
            const bool is_header = std::any_of(cells.begin(), cells.end(), [](const std::string &c) {
                double v = 0.0;
                return !c.empty() && !parse_number(c, v);
            });
            if (!is_header && std::any_of(cells.begin(), cells.end(), [](const std::string &c) { return c.empty(); }))
                throw InputError(where + std::to_string(line_no) + ": an empty cell in the first data row");
            if (is_header && header.empty()) {
                header = cells;
                continue;
            }
            choose_columns(cells, line_no);
            layout_known = true;
            for (const Series &s : rec.axes)
                fast_index.push_back(s.column_index);
            if (time_index != SIZE_MAX)
                fast_index.push_back(time_index);
            for (std::size_t i : fast_index)
                fast_needed = std::max(fast_needed, i + 1);
            take_row(cells, line_no);
            continue;
        }
        take_row(split(t, delim), line_no);
    }
    if (rec.axes.empty() || rec.axes[0].values.empty()) {
        // Still report a bad column name against the header we saw.
        if (!header.empty()) {
            for (const auto &w : wanted)
                find_column(w, "column");
            if (!time_column.empty())
                find_column(time_column, "time column");
        }
        throw InputError(path + ": no data rows" + (header.empty() ? std::string() : " after the header"));
    }
    for (auto &s : rec.axes) {
        s.preamble = rec.preamble;
        s.rate_hz = rec.rate_hz;
    }
    analyse_time(rec);
    return rec;
}

std::vector<std::string> read_header(const std::string &path)
{
    LineReader reader(path);
    std::string line;
    while (reader.next(line)) {
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#')
            continue;
        const Delim delim = detect_delimiter(t);
        std::vector<std::string> cells = split(t, delim);
        double v0 = 0.0, v1 = 0.0;
        if (cells.size() == 2 && !parse_number(cells[0], v0) && parse_number(cells[1], v1) && delim != Delim::whitespace)
            continue; // preamble
        const bool is_header = std::any_of(cells.begin(), cells.end(), [](const std::string &c) {
            double v = 0.0;
            return !parse_number(c, v);
        });
        return is_header ? cells : std::vector<std::string>{};
    }
    return {};
}

Series read_series(const std::string &path, const std::string &column, double scale)
{
    if (column.find(',') != std::string::npos)
        throw InputError("--column: this command takes one column, got \"" + column + "\"");
    Recording r = read_recording(path, column, "", scale);
    return std::move(r.axes.front());
}

} // namespace gyrf_tool
