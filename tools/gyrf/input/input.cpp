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

#include "block_pipeline.hpp"

namespace gyrf_tool {

namespace {

using namespace text_input;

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
