// The text reader: the start of the file line by line (preamble, header,
// the first data row fix the layout), then the rest in blocks (regular files)
// or line by line (stdin, pipes); then the stamps' grid.
#include "text_recording.hpp"

#include "block_pipeline.hpp"
#include "line_reader.hpp"
#include "text_cells.hpp"
#include "util/error.hpp"
#include "util/huge_pages.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>

namespace gyrf::core::text {

std::size_t TextRecording::line_of(std::size_t sample) const
{
    std::size_t lo = 0, hi = lines.size(); // the last run starting at or before sample
    while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        (lines[mid].first_sample <= sample ? lo : hi) = mid;
    }
    return lines.empty() ? 0 : lines[lo].first_line + (sample - lines[lo].first_sample);
}

namespace {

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

// Preamble keys that give the sample rate, lower case.
bool is_rate_key(const std::string &key)
{
    static const char *const kKeys[] = {"fs", "rate", "rate_hz", "sample_rate", "sampling_frequency"};
    const std::string k = lower(key);
    return std::any_of(std::begin(kKeys), std::end(kKeys), [&](const char *r) { return k == r; });
}

// A `key,value` (or `key value`) preamble line: a name, then one number.
bool is_preamble_line(const std::vector<std::string> &cells)
{
    double v0 = 0.0, v1 = 0.0;
    return cells.size() == 2 && !cells[0].empty() && !parse_number(cells[0], v0) && parse_number(cells[1], v1);
}

// A first data row may end in its separator ("1,2,3,", as some loggers
// write every row): that last empty cell is no column when the row has no
// header, or one cell more than its header. (Under a header of as many
// cells it is a hole: "a,b" then "1,".)
void drop_trailing_empty(std::vector<std::string> &cells, Delim d, const std::vector<std::string> &header)
{
    if (d != Delim::whitespace && cells.size() > 1 && cells.back().empty() &&
        (header.empty() || cells.size() == header.size() + 1))
        cells.pop_back();
}

// The first byte no text recording holds (a control character other than
// tab, newline, carriage return, form feed, or DEL) in the first 64 KiB of a
// file that is not gzip: its offset, its 1-based line and its value; offset
// -1 when there is none. Why here: a binary file's first line would
// otherwise be judged a header or a row, with a message that names neither.
struct BinaryByte {
    long offset = -1;
    std::size_t line = 1;
    unsigned value = 0;
};
BinaryByte find_binary_byte(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::vector<char> head(65536);
    f.read(head.data(), static_cast<std::streamsize>(head.size()));
    const auto n = static_cast<std::size_t>(f.gcount());
    BinaryByte b;
    if (n >= 2 && static_cast<unsigned char>(head[0]) == 0x1f && static_cast<unsigned char>(head[1]) == 0x8b)
        return b;
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = static_cast<unsigned char>(head[i]);
        if (c == '\n')
            ++b.line;
        if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f') || c == 0x7f) {
            b.offset = static_cast<long>(i);
            b.value = c;
            return b;
        }
    }
    return b;
}

// What a path is, before anything opens it (a FIFO would block the reader).
void check_path(const std::string &path, const TextOptions &o)
{
    if (path == "-")
        return;
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        fail(ErrorKind::io, path + ": cannot open: " + std::strerror(errno));
    if (S_ISDIR(st.st_mode))
        fail(ErrorKind::io, path + ": a folder, not a recording");
    if (o.regular_file_only && !S_ISREG(st.st_mode))
        fail(ErrorKind::io, path + ": " +
                                (S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISSOCK(st.st_mode) ? "a socket" : "a device") +
                                ", not a regular file");
    if (!S_ISREG(st.st_mode))
        return;
    if (st.st_size == 0)
        fail(ErrorKind::bad_data, path + ": no data rows (the file is empty)");
    const BinaryByte b = find_binary_byte(path);
    if (b.offset >= 0) {
        char what[48];
        std::snprintf(what, sizeof what, b.value == 0 ? "a NUL byte" : "a binary byte (0x%02x)", b.value);
        fail(ErrorKind::bad_data, path + ":" + std::to_string(b.line) + ": " + what + " at offset " +
                                      std::to_string(b.offset) +
                                      ": unknown format, not a text recording nor a bag (MCAP, ROS 1 .bag, ROS 2 "
                                      ".db3 or folder)");
    }
}

void push_line(std::vector<LineRun> &runs, std::size_t sample, std::size_t line, std::size_t &last_line)
{
    if (runs.empty() || line != last_line + 1)
        runs.push_back({sample, line});
    last_line = line;
}

class Reader {
public:
    Reader(const std::string &path, const TextOptions &o) : o_(o), reader_(path)
    {
        rec_.file = path;
        rec_.time_column = o.time_column;
        where_ = path + ":";
        gyro_ = split_list(o.columns);
        accel_ = split_list(o.accel_columns);
        for (const auto *list : {&gyro_, &accel_})
            for (const auto &w : *list)
                if (w.empty())
                    fail(ErrorKind::invalid_argument,
                         std::string(list == &gyro_ ? "columns" : "accel columns") + ": empty name in \"" +
                             (list == &gyro_ ? o.columns : o.accel_columns) + "\"");
    }

    TextRecording run()
    {
        std::string line;
        while (reader_.next(line)) {
            const std::size_t line_no = reader_.number();
            const std::string_view tv = strip_view(line);
            if (tv.empty() || tv[0] == '#')
                continue;
            if (layout_known_) {
                take_line(tv, line_no);
                continue;
            }
            if (start(std::string(tv), line_no)) {
                if (reader_.regular_file()) {
                    read_rest_in_blocks();
                    break;
                }
            }
        }
        rec_.notes = reader_.truncated_note().empty() ? notes_ : reader_.truncated_note();
        if (rec_.axes.empty() || rec_.axes[0].values.empty()) {
            // Still report a bad column name against the header seen.
            if (!header_.empty()) {
                for (const auto &w : gyro_)
                    find_column(w, "column");
                for (const auto &w : accel_)
                    find_column(w, "column");
                if (!o_.time_column.empty())
                    find_column(o_.time_column, "time column");
            }
            fail(ErrorKind::bad_data, rec_.file + ": no data rows" + (header_.empty() ? std::string() : " after the header"));
        }
        fit_grid();
        rec_.header = header_;
        return std::move(rec_);
    }

private:
    std::size_t find_column(const std::string &name, const char *what) const
    {
        if (is_all_digits(name)) {
            if (name.size() > 6)
                fail(ErrorKind::invalid_argument,
                     std::string(what) + " " + name.substr(0, 12) + ": no file has that many columns");
            return static_cast<std::size_t>(std::stoul(name));
        }
        for (std::size_t i = 0; i < header_.size(); ++i)
            if (header_[i] == name)
                return i;
        // The first 12 names, each cut at 24 bytes: a message, not the header.
        std::string names;
        for (std::size_t i = 0; i < header_.size() && i < 12; ++i)
            names += (i ? ", " : "") + (header_[i].size() > 24 ? header_[i].substr(0, 24) + "..." : header_[i]);
        if (header_.size() > 12)
            names += ", ... " + std::to_string(header_.size()) + " in all";
        fail(ErrorKind::invalid_argument,
             where_ + " no " + what + " named \"" + name.substr(0, 40) + "\"" +
                 (header_.empty() ? std::string(" (the file has no header row)") : " (columns: " + names + ")"));
    }

    // The preamble, the header or the first data row; true once the layout is fixed.
    bool start(const std::string &t, std::size_t line_no)
    {
        delim_ = detect_delimiter(t);
        std::vector<std::string> cells = split(t, delim_);
        if (preamble_allowed_ && is_preamble_line(cells)) {
            auto it = std::find_if(rec_.preamble.begin(), rec_.preamble.end(),
                                   [&](const auto &kv) { return kv.first == cells[0]; });
            if (it == rec_.preamble.end())
                rec_.preamble.emplace_back(cells[0], cells[1]);
            else
                it->second = cells[1];
            if (is_rate_key(cells[0])) {
                double v = 0.0;
                parse_number(cells[1], v);
                rec_.rate_hz = v;
            }
            return false;
        }
        preamble_allowed_ = false;
        const bool is_header = std::any_of(cells.begin(), cells.end(), [](const std::string &c) {
            double v = 0.0;
            return !c.empty() && !parse_number(c, v);
        });
        if (!is_header)
            drop_trailing_empty(cells, delim_, header_);
        if (!is_header && std::any_of(cells.begin(), cells.end(), [](const std::string &c) { return c.empty(); }))
            fail(ErrorKind::bad_data, where_ + std::to_string(line_no) + ": an empty cell in the first data row");
        if (is_header && header_.empty()) {
            header_ = cells;
            return false;
        }
        choose_columns(cells, line_no);
        layout_known_ = true;
        for (const TextColumn &c : rec_.axes) {
            layout_.index.push_back(c.index);
            layout_.names.push_back(c.name);
            layout_.factor.push_back(c.accel ? o_.accel_scale : o_.scale);
        }
        if (time_index_ != SIZE_MAX) {
            layout_.index.push_back(time_index_);
            layout_.names.push_back(o_.time_column);
            layout_.factor.push_back(1.0);
        }
        layout_.delim = delim_;
        for (std::size_t i : layout_.index)
            layout_.needed = std::max(layout_.needed, i + 1);
        file_bytes_ = reader_.size_hint();
        take_cells(cells, line_no);
        return true;
    }

    void choose_columns(const std::vector<std::string> &first_row, std::size_t line_no)
    {
        if (!o_.time_column.empty())
            time_index_ = find_column(o_.time_column, "time column");
        std::vector<std::size_t> gyro;
        if (gyro_.empty() && accel_.empty()) {
            for (std::size_t i = 0; i < first_row.size(); ++i) {
                double v = 0.0;
                if (i != time_index_ && parse_number(first_row[i], v)) {
                    gyro.push_back(i);
                    break;
                }
            }
            if (gyro.empty())
                fail(ErrorKind::bad_data, where_ + std::to_string(line_no) + ": no numeric column in the first data row");
        } else {
            for (const auto &w : gyro_)
                gyro.push_back(find_column(w, "column"));
        }
        auto add = [&](std::size_t i, bool accel) {
            TextColumn c;
            c.index = i;
            c.accel = accel;
            c.name = i < header_.size() ? header_[i] : "column " + std::to_string(i);
            if (i == time_index_)
                fail(ErrorKind::invalid_argument, "column " + c.name + " is also the time column");
            rec_.axes.push_back(std::move(c));
        };
        for (std::size_t i : gyro)
            add(i, false);
        for (const auto &w : accel_)
            add(find_column(w, "column"), true);
    }

    // One cell of the line-by-line path: general_cell's checks, placed at the line.
    double cell_value(const std::vector<std::string> &cells, std::size_t k, std::size_t line_no) const
    {
        try {
            return general_cell(cells, layout_.index[k], layout_.names[k], layout_.factor[k]);
        } catch (const RowFault &f) {
            fail(ErrorKind::bad_data, where_ + std::to_string(line_no) + ": " + f.what);
        }
    }

    void take_cells(const std::vector<std::string> &cells, std::size_t line_no)
    {
        const std::size_t axes = rec_.axes.size();
        for (std::size_t k = 0; k < layout_.index.size(); ++k) {
            const double v = cell_value(cells, k, line_no);
            (k < axes ? rec_.axes[k].values : rec_.time_s).push_back(v);
        }
        push_line(rec_.lines, rec_.rows() - 1, line_no, last_line_);
    }

    // A row of stdin or a pipe, after the first.
    void take_line(std::string_view tv, std::size_t line_no)
    {
        const std::size_t axes = rec_.axes.size();
        if (fast_.parse(tv, delim_, layout_.index, layout_.needed)) {
            bool finite = true;
            for (std::size_t k = 0; k < layout_.index.size(); ++k)
                finite = finite && std::isfinite(fast_.value(k) * layout_.factor[k]);
            if (finite) {
                for (std::size_t k = 0; k < layout_.index.size(); ++k)
                    (k < axes ? rec_.axes[k].values : rec_.time_s).push_back(fast_.value(k) * layout_.factor[k]);
                push_line(rec_.lines, rec_.rows() - 1, line_no, last_line_);
                return;
            }
        }
        take_cells(split(std::string(tv), delim_), line_no);
    }

    // The rows after the first data row, through the block pipeline, in file order.
    void read_rest_in_blocks()
    {
        const std::size_t width = layout_.index.size();
        const std::size_t axes = rec_.axes.size();
        std::size_t lines_before = reader_.number(); // lines before the next block
        BlockPipeline pipeline(reader_, reader_.take_buffered(), layout_);
        bool reserved = false;
        while (std::unique_ptr<TextBlock> b = pipeline.next()) {
            if (!reserved && file_bytes_ > 0 && b->rows > 0) {
                // Sized once for the whole file from this block's bytes per
                // row (plus 2 %): no doubling, whose copies and page faults
                // were a third of the reading time; backed by huge pages where
                // the kernel offers them (the first touch of 80 MB of 4 KiB
                // pages costs 0.2 s, in the one thread that cannot run in parallel).
                const double rows = static_cast<double>(file_bytes_) /
                                        (static_cast<double>(b->text.size) / static_cast<double>(b->rows)) * 1.02 +
                                    64.0;
                if (rows < 4e9) {
                    auto reserve = [&](std::vector<double> &v) {
                        const std::vector<double> kept = v; // the first data row
                        reserve_huge(v, static_cast<std::size_t>(rows));
                        v.assign(kept.begin(), kept.end());
                    };
                    for (TextColumn &c : rec_.axes)
                        reserve(c.values);
                    if (width > axes)
                        reserve(rec_.time_s);
                }
                reserved = true;
            }
            // Rows up to a fault are kept; the fault then ends the reading.
            const std::size_t before = rec_.rows();
            for (std::size_t k = 0; k < width; ++k) {
                std::vector<double> &out = k < axes ? rec_.axes[k].values : rec_.time_s;
                const double *column = b->values.data() + k * b->stride;
                out.insert(out.end(), column, column + b->rows);
            }
            for (const auto &run : b->runs)
                push_line(rec_.lines, before + run.first, lines_before + run.second + 1, last_line_);
            // push_line records only a run's first line; the rest of each run follows it.
            if (!rec_.lines.empty() && b->rows > 0)
                last_line_ = rec_.line_of(rec_.rows() - 1);
            if (b->faulty)
                fail(ErrorKind::bad_data, rec_.file + ":" + std::to_string(lines_before + b->fault_line + 1) + ": " + b->fault);
            lines_before += b->lines;
            if (b->truncated)
                notes_ = rec_.file + ": the gzip data end early after line " + std::to_string(lines_before) +
                         " (a recording cut short?); read up to the last complete line";
            pipeline.recycle(std::move(b));
        }
    }

    // The stamps' grid; a series no one-rate grid explains is refused at its line.
    void fit_grid()
    {
        if (rec_.time_s.size() < 2)
            return;
        std::size_t fault = 0;
        try {
            rec_.grid = fit_stamp_grid(rec_.time_s.data(), nullptr, rec_.time_s.size(), &fault);
        } catch (const Error &e) {
            fail(ErrorKind::bad_data,
                 rec_.file + ":" + std::to_string(rec_.line_of(fault)) + ": " + rec_.time_column + ": " + e.what());
        }
        rec_.has_grid = true;
    }

    const TextOptions &o_;
    LineReader reader_;
    TextRecording rec_;
    std::string where_, notes_;
    std::vector<std::string> gyro_, accel_, header_;
    Delim delim_ = Delim::comma;
    bool layout_known_ = false, preamble_allowed_ = true;
    std::size_t time_index_ = SIZE_MAX, last_line_ = 0, file_bytes_ = 0;
    RowLayout layout_;
    FastRow fast_;
};

} // namespace

TextRecording read_text_recording(const std::string &path, const TextOptions &options)
{
    check_path(path, options);
    return Reader(path, options).run();
}

} // namespace gyrf::core::text
