// The block pipeline of the text reader: every row after the first data row
// of a regular file, read by one thread in blocks of whole lines (inflated
// when gzip), parsed by the other cores, appended in file order (input.cpp).
#pragma once

#include "line_reader.hpp"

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
// for messages, the separator, and each column's scale (1 for the time column).
struct RowLayout {
    Delim delim = Delim::comma;
    std::vector<std::size_t> index;
    std::vector<std::string> names;
    std::vector<double> factor; // one per index
    std::size_t needed = 0;     // fields a row must have for the fast path
};

// A row's fault, without its place: the thread that knows the line numbers adds it.
struct RowFault {
    std::string what;
};

// One cell of the general path as a finite value times factor.
inline double general_cell(const std::vector<std::string> &cells, std::size_t i, const std::string &name, double factor)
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
        throw RowFault{"value overflows after scaling: " + quoted(cell)};
    return scaled;
}

// The values of one row (trimmed, neither blank nor a comment) into
// out[0 .. index.size()). Throws RowFault.
inline void parse_row(std::string_view row, const RowLayout &layout, FastRow &fast, double *out)
{
    if (fast.parse_direct(row, layout.delim, layout.index, layout.needed) ||
        fast.parse(row, layout.delim, layout.index, layout.needed)) {
        bool finite = true;
        for (std::size_t k = 0; k < layout.index.size(); ++k) {
            out[k] = fast.value(k) * layout.factor[k];
            finite = finite && std::isfinite(out[k]);
        }
        if (finite)
            return;
    }
    const std::vector<std::string> cells = split(std::string(row), layout.delim);
    for (std::size_t k = 0; k < layout.index.size(); ++k)
        out[k] = general_cell(cells, layout.index[k], layout.names[k], layout.factor[k]);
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

inline void parse_block(TextBlock &b, const RowLayout &layout, FastRow &fast)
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

} // namespace gyrf::core::text
