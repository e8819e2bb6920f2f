#include "input.hpp"
#include "bag_input.hpp"
#include "time_grid.hpp"
#include "util/huge_pages.hpp"

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <iostream>
#include <memory>
#include <mutex>
#include <string_view>
#include <system_error>
#include <thread>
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

// Without surrounding white space (a whole line: its quotes are its cells').
std::string_view strip_view(std::string_view s)
{
    std::size_t b = 0, e = s.size();
    while (b < e && is_space(s[b]))
        ++b;
    while (e > b && is_space(s[e - 1]))
        --e;
    return s.substr(b, e - b);
}

// A cell without surrounding white space; quoted cells ("gx") lose their quotes.
std::string_view trim_view(std::string_view s)
{
    s = strip_view(s);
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

// ---- The block pipeline: every row after the first data row of a regular file.
//
// One thread reads the file (inflating a gzip one) in blocks of whole lines,
// the other cores parse blocks into values, and the calling thread appends
// them in file order: reading at several times one core's parsing speed, and
// a .gz file at the speed of zlib's inflation. Every row is parsed as the
// line-by-line reader parses it (the same fast path, the same general path
// and messages); a fault ends the reading at the first faulty line in file
// order, named by its number.

// What each data row holds once the header and the first data row fixed the
// layout: the columns to read (the axes', then the time column's), their names
// for messages, the separator, and the scale of the axes.
struct RowLayout {
    Delim delim = Delim::comma;
    std::vector<std::size_t> index;
    std::vector<std::string> names;
    std::size_t needed = 0; // fields a row must have for the fast path
    std::size_t axes = 0;   // index[0 .. axes) are scaled
    double scale = 1.0;
};

// A row's fault, without its place: the thread that knows the line numbers adds it.
struct RowFault {
    std::string what;
};

// One cell of the general path as a finite value times factor.
double general_cell(const std::vector<std::string> &cells, std::size_t i, const std::string &name, double factor)
{
    if (i >= cells.size())
        throw RowFault{"missing column " + std::to_string(i) + " (the row has " + std::to_string(cells.size()) + " field" +
                       (cells.size() == 1 ? "" : "s") + ")"};
    const std::string &cell = cells[i];
    double v = 0.0;
    if (cell.empty())
        throw RowFault{"empty cell in column " + name};
    if (!parse_number(cell, v))
        throw RowFault{"not a number: " + quoted(cell)};
    if (!std::isfinite(v))
        throw RowFault{"not a finite number: " + quoted(cell)};
    const double scaled = v * factor;
    if (!std::isfinite(scaled))
        throw RowFault{"value overflows after --scale: " + quoted(cell)};
    return scaled;
}

// The values of one row (trimmed, neither blank nor a comment) into
// out[0 .. index.size()). Throws RowFault.
void parse_row(std::string_view row, const RowLayout &layout, FastRow &fast, double *out)
{
    if (fast.parse_direct(row, layout.delim, layout.index, layout.needed) ||
        fast.parse(row, layout.delim, layout.index, layout.needed)) {
        bool finite = true;
        for (std::size_t k = 0; k < layout.axes; ++k) {
            out[k] = fast.value(k) * layout.scale;
            finite = finite && std::isfinite(out[k]);
        }
        if (finite) {
            for (std::size_t k = layout.axes; k < layout.index.size(); ++k)
                out[k] = fast.value(k);
            return;
        }
    }
    const std::vector<std::string> cells = split(std::string(row), layout.delim);
    for (std::size_t k = 0; k < layout.index.size(); ++k)
        out[k] = general_cell(cells, layout.index[k], layout.names[k], k < layout.axes ? layout.scale : 1.0);
}

// A byte buffer that grows without zero-filling (std::string::resize writes
// every byte it adds: a tenth of the reading time).
struct ByteBuffer {
    std::unique_ptr<char[]> bytes;
    std::size_t size = 0, capacity = 0;
    char *data() { return bytes.get(); }
    const char *data() const { return bytes.get(); }
    void reserve(std::size_t n)
    {
        if (n <= capacity)
            return;
        std::unique_ptr<char[]> grown(new char[n]);
        if (size)
            std::memcpy(grown.get(), bytes.get(), size);
        bytes = std::move(grown);
        capacity = n;
    }
};

struct TextBlock {
    ByteBuffer text;        // whole lines; at the end of the file the last may lack its newline
    std::string read_fault; // a read failure right after text ("" none)
    bool last = false;      // the file's last block
    bool truncated = false; // a gzip stream cut short after text
    // Filled by the parser:
    bool parsed = false;
    std::size_t lines = 0, rows = 0;
    std::vector<double> values; // column k at values[k * stride], layout.index order
    std::size_t stride = 0;
    std::vector<std::pair<std::size_t, std::size_t>> runs; // (first row, its line from 0) of rows on consecutive lines
    bool faulty = false;
    std::size_t fault_line = 0; // from 0 within the block
    std::string fault;
};

void parse_block(TextBlock &b, const RowLayout &layout, FastRow &fast)
{
    const std::size_t width = layout.index.size();
    const char *p = b.text.data(), *const end = p + b.text.size;
    const void *nul = std::memchr(p, '\0', b.text.size);
    b.stride = static_cast<std::size_t>(std::count(p, end, '\n')) + 1;
    if (b.values.size() < b.stride * width) // a recycled block keeps its values' memory
        b.values.resize(b.stride * width);
    b.runs.clear();
    b.faulty = false;
    double row_values[64];
    std::vector<double> wide_row(width > 64 ? width : 0);
    double *one = width > 64 ? wide_row.data() : row_values;
    std::size_t line = 0, row = 0;
    bool in_run = false;
    auto fail_at = [&](std::string what) {
        b.faulty = true;
        b.fault_line = line;
        b.fault = std::move(what);
        b.lines = line;
        b.rows = row;
    };
    while (p < end) {
        const char *nl = static_cast<const char *>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        const char *line_end = nl ? nl : end;
        if (nul && static_cast<const char *>(nul) < line_end)
            return fail_at("a NUL byte in the line (binary data?)");
        if (static_cast<std::size_t>(line_end - p) > kMaxLine)
            return fail_at("line longer than 1 MiB (not a text recording?)");
        const std::string_view row_text = strip_view(std::string_view(p, static_cast<std::size_t>(line_end - p)));
        if (!row_text.empty() && row_text[0] != '#') {
            try {
                parse_row(row_text, layout, fast, one);
            } catch (const RowFault &f) {
                return fail_at(f.what);
            }
            for (std::size_t k = 0; k < width; ++k)
                b.values[k * b.stride + row] = one[k];
            if (!in_run)
                b.runs.emplace_back(row, line);
            in_run = true;
            ++row;
        } else {
            in_run = false;
        }
        ++line;
        p = nl ? nl + 1 : end;
    }
    b.lines = line;
    b.rows = row;
    if (!b.read_fault.empty())
        fail_at(b.read_fault);
}

// The threads of one reading, and the blocks between them (in file order; the
// front is the next to append). Bounded: the reader waits while `capacity`
// blocks are in flight.
class BlockPipeline {
public:
    BlockPipeline(LineReader &reader, std::string buffered, const RowLayout &layout)
        : reader_(reader), layout_(layout)
    {
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        const unsigned parsers = std::min(4u, cores);
        capacity_ = 2 * parsers + 2;
        threads_.emplace_back([this, first = std::move(buffered)] { read_loop(first); });
        for (unsigned i = 0; i < parsers; ++i)
            threads_.emplace_back([this] { parse_loop(); });
    }
    ~BlockPipeline()
    {
        {
            std::lock_guard<std::mutex> lock(mu_);
            stop_ = true;
        }
        changed_.notify_all();
        for (auto &t : threads_)
            t.join();
    }
    BlockPipeline(const BlockPipeline &) = delete;
    BlockPipeline &operator=(const BlockPipeline &) = delete;

    // A block whose rows have been taken, for the reader to fill again.
    void recycle(std::unique_ptr<TextBlock> b)
    {
        std::lock_guard<std::mutex> lock(mu_);
        if (free_.size() < capacity_)
            free_.push_back(std::move(b));
    }

    // The next block in file order once parsed; nullptr after the last.
    std::unique_ptr<TextBlock> next()
    {
        std::unique_lock<std::mutex> lock(mu_);
        changed_.wait(lock, [&] { return (!blocks_.empty() && blocks_.front()->parsed) || (blocks_.empty() && read_done_); });
        if (blocks_.empty())
            return nullptr;
        std::unique_ptr<TextBlock> b = std::move(blocks_.front());
        blocks_.pop_front();
        --parse_cursor_;
        lock.unlock();
        changed_.notify_all();
        return b;
    }

private:
    // Twice the longest line: a block without a newline holds an over-long
    // one. Small enough that the blocks in flight stay in the caches' reach
    // and few fresh pages are touched.
    static constexpr std::size_t kBlockBytes = 2 * kMaxLine;

    void push(std::unique_ptr<TextBlock> b)
    {
        std::unique_lock<std::mutex> lock(mu_);
        changed_.wait(lock, [&] { return stop_ || blocks_.size() < capacity_; });
        if (stop_)
            return;
        blocks_.push_back(std::move(b));
        lock.unlock();
        changed_.notify_all();
    }
    bool stopping()
    {
        std::lock_guard<std::mutex> lock(mu_);
        return stop_;
    }

    // A block to fill: a recycled one (its buffers keep their memory: no
    // fresh pages to fault in per block) or a new one.
    std::unique_ptr<TextBlock> take_free()
    {
        std::unique_ptr<TextBlock> b;
        {
            std::lock_guard<std::mutex> lock(mu_);
            if (!free_.empty()) {
                b = std::move(free_.back());
                free_.pop_back();
            }
        }
        if (!b)
            b = std::make_unique<TextBlock>();
        b->text.size = 0;
        b->read_fault.clear();
        b->fault.clear();
        b->last = b->truncated = b->parsed = b->faulty = false;
        b->lines = b->rows = b->fault_line = 0;
        b->text.reserve(kBlockBytes);
        return b;
    }

    void read_loop(const std::string &buffered)
    {
        try {
            ByteBuffer carry; // the partial line after a block's last newline
            carry.reserve(std::max(kBlockBytes, buffered.size()));
            std::memcpy(carry.data(), buffered.data(), buffered.size());
            carry.size = buffered.size();
            for (bool last = false; !last && !stopping();) {
                std::unique_ptr<TextBlock> b = take_free();
                b->text.reserve(carry.size + kBlockBytes);
                std::memcpy(b->text.data(), carry.data(), carry.size);
                b->text.size = carry.size;
                carry.size = 0;
                LineReader::BulkEnd end;
                if (b->text.size < kBlockBytes)
                    b->text.size += reader_.read_bulk(b->text.data() + b->text.size, kBlockBytes - b->text.size, end);
                const char *d = b->text.data();
                const auto *nl = static_cast<const char *>(b->text.size ? memrchr(d, '\n', b->text.size) : nullptr);
                const std::size_t whole = nl ? static_cast<std::size_t>(nl - d) + 1 : 0; // bytes of whole lines
                if (end.eof) {
                    last = true;
                    // A stream cut short or a failed read: its partial last row goes.
                    if (end.truncated || !end.error.empty())
                        b->text.size = whole;
                    b->truncated = end.truncated;
                    b->read_fault = end.error;
                } else if (whole == 0) {
                    // No newline in a whole block: a line over the limit.
                    b->read_fault = "line longer than 1 MiB (not a text recording?)";
                    b->text.size = 0;
                    last = true;
                } else {
                    std::memcpy(carry.data(), d + whole, b->text.size - whole);
                    carry.size = b->text.size - whole;
                    b->text.size = whole;
                }
                b->last = last;
                push(std::move(b));
            }
        } catch (const std::exception &e) { // out of memory: the reading ends with it
            auto b = std::make_unique<TextBlock>();
            b->read_fault = std::string("cannot read on: ") + e.what();
            b->last = true;
            push(std::move(b));
        }
        {
            std::lock_guard<std::mutex> lock(mu_);
            read_done_ = true;
        }
        changed_.notify_all();
    }

    void parse_loop()
    {
        FastRow fast;
        for (;;) {
            TextBlock *b = nullptr;
            {
                std::unique_lock<std::mutex> lock(mu_);
                changed_.wait(lock, [&] { return stop_ || parse_cursor_ < blocks_.size() || read_done_; });
                if (stop_ || parse_cursor_ >= blocks_.size())
                    return;
                b = blocks_[parse_cursor_++].get();
            }
            try {
                parse_block(*b, layout_, fast);
            } catch (const std::exception &e) {
                b->faulty = true;
                b->fault_line = b->lines;
                b->fault = std::string("cannot read on: ") + e.what();
            }
            {
                std::lock_guard<std::mutex> lock(mu_);
                b->parsed = true;
            }
            changed_.notify_all();
        }
    }

    LineReader &reader_;
    const RowLayout &layout_;
    std::mutex mu_;
    std::condition_variable changed_;
    std::deque<std::unique_ptr<TextBlock>> blocks_;
    std::vector<std::unique_ptr<TextBlock>> free_;
    std::size_t parse_cursor_ = 0; // blocks_[parse_cursor_] is the next to parse
    std::size_t capacity_ = 4;
    bool read_done_ = false, stop_ = false;
    std::vector<std::thread> threads_;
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

void apply_time_grid(Recording &r, const TimeGrid &grid)
{
    // The library's rate itself (1 / (1 / rate) can differ from it in the last bit).
    r.time_rate_hz = grid.quality.rate_hz;
    r.time_jitter_s = grid.quality.jitter_max_s;
    r.stamp_quality = grid.quality;
    r.gap_rows = grid.holes;
    r.gaps = grid.quality.gaps;
    r.missing_samples = grid.quality.missing;
    r.largest_gap = grid.quality.largest_gap;
    r.largest_gap_line = grid.quality.gaps > 0 ? r.axes[0].lines[grid.quality.largest_gap_index] : 0;
}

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
    apply_time_grid(r, grid);
}


namespace {
// The rows after the first data row, through the block pipeline, appended to
// rec in file order (file_bytes: the whole file's size estimate, 0 unknown).
void read_rest_in_blocks(LineReader &reader, const RowLayout &layout, Recording &rec, std::size_t file_bytes)
{
    const std::size_t width = layout.index.size();
    const bool timed = width > layout.axes;
    std::size_t lines_before = reader.number(); // lines before the next block
    BlockPipeline pipeline(reader, reader.take_buffered(), layout);
    bool reserved = false;
    while (std::unique_ptr<TextBlock> b = pipeline.next()) {
        if (!reserved && file_bytes > 0 && b->rows > 0) {
            // Sized once for the whole file from this block's bytes per row
            // (plus 2 %): no doubling, whose copies and page faults were a
            // third of the reading time.
            const double rows = static_cast<double>(file_bytes) / (static_cast<double>(b->text.size) /
                                                                     static_cast<double>(b->rows)) * 1.02 + 64.0;
            if (rows < 4e9) {
                // Backed by huge pages where the kernel offers them: the first
                // touch of 80 MB of 4 KiB pages costs 0.2 s here, in this
                // thread, the one that cannot run in parallel.
                auto reserve = [&](std::vector<double> &v) {
                    const std::vector<double> kept = v; // the first data row
                    gyrf::core::reserve_huge(v, static_cast<std::size_t>(rows));
                    v.assign(kept.begin(), kept.end());
                };
                for (Series &s : rec.axes)
                    reserve(s.values);
                if (timed)
                    reserve(rec.time_s);
            }
            reserved = true;
        }
        // Rows up to a fault are kept as the line reader would have kept them
        // before throwing; the fault then ends the reading.
        for (std::size_t k = 0; k < width; ++k) {
            std::vector<double> &out = k < layout.axes ? rec.axes[k].values : rec.time_s;
            const double *column = b->values.data() + k * b->stride;
            out.insert(out.end(), column, column + b->rows);
        }
        for (std::size_t i = 0; i < b->runs.size(); ++i) {
            const std::size_t first = b->runs[i].first;
            const std::size_t count = (i + 1 < b->runs.size() ? b->runs[i + 1].first : b->rows) - first;
            for (Series &s : rec.axes)
                s.lines.push_run(lines_before + b->runs[i].second + 1, count);
        }
        if (b->faulty)
            throw InputError(rec.file + ":" + std::to_string(lines_before + b->fault_line + 1) + ": " + b->fault);
        lines_before += b->lines;
        if (b->truncated)
            std::cerr << "gyrf: warning: " << rec.file << ": the gzip data end early after line " << lines_before
                      << " (a recording cut short?); read up to the last complete line\n";
        pipeline.recycle(std::move(b));
    }
}
} // namespace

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
    // One cell of the line-by-line path: general_cell's checks, placed at the line.
    auto cell_value = [&](const std::vector<std::string> &cells, std::size_t i, const std::string &name,
                          std::size_t line_no, double factor) {
        try {
            return general_cell(cells, i, name, factor);
        } catch (const RowFault &f) {
            throw InputError(where + std::to_string(line_no) + ": " + f.what);
        }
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
        const std::string_view tv = strip_view(line);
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
            if (reader.regular_file()) {
                RowLayout layout;
                layout.delim = delim;
                layout.index = fast_index;
                layout.needed = fast_needed;
                layout.axes = rec.axes.size();
                layout.scale = scale;
                for (const Series &s : rec.axes)
                    layout.names.push_back(s.column);
                if (time_index != SIZE_MAX)
                    layout.names.push_back(time_column);
                read_rest_in_blocks(reader, layout, rec, file_bytes);
                break;
            }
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
        const std::string t(strip_view(line));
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
