// The tool's recordings: a text file through the library's reader
// (gyrf-recording.h), a bag through bag_input.cpp; the stamps' grid into
// the Recording either way.
#include "input.hpp"
#include "bag_input.hpp"
#include "time_grid.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

namespace gyrf_tool {

namespace {

std::string trim(const std::string &s)
{
    std::size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b])))
        ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1])))
        --e;
    return s.substr(b, e - b);
}

// A whole-string number (strtod, the "C" locale).
bool parse_number(const std::string &text, double &out)
{
    if (text.empty())
        return false;
    char *end = nullptr;
    out = std::strtod(text.c_str(), &end);
    return end != text.c_str() && *end == '\0';
}

struct RecordingCloser {
    void operator()(gyrf_recording *r) const { gyrf_recording_close(r); }
};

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
        grid = fit_time_grid(r.time_s.data(), r.time_s.size());
    } catch (const TimeStampError &e) {
        throw InputError(r.file + ":" + (r.row_name == "line" ? "" : " " + r.row_name + " ") +
                         std::to_string(r.axes[0].lines[e.row]) + ": " + r.time_column + ": " + e.what());
    }
    apply_time_grid(r, grid);
}

Recording read_text(const std::string &path, const TextChoice &choice)
{
    gyrf_recording_options o{};
    o.struct_size = sizeof o;
    o.columns = choice.columns.c_str();
    o.time_column = choice.time_column.c_str();
    o.accel_columns = choice.accel_columns.c_str();
    o.scale = choice.scale;
    o.accel_scale = choice.accel_scale;
    o.regular_file_only = choice.regular_file_only ? 1 : 0;
    gyrf_recording *raw = nullptr;
    if (gyrf_recording_open(&raw, path.c_str(), &o) != GYRF_OK)
        throw InputError(gyrf_recording_open_error());
    // Shared with every column viewing its samples (Samples): the handle
    // lives as long as the last of them.
    const std::shared_ptr<gyrf_recording> text(raw, RecordingCloser());
    std::size_t rows = 0, columns = 0;
    double rate = 0.0;
    int has_time = 0;
    gyrf_recording_info(text.get(), &rows, &columns, &rate, &has_time);
    Recording rec;
    rec.file = path;
    for (std::size_t i = 0;; ++i) {
        const char *key = nullptr, *value = nullptr;
        if (gyrf_recording_preamble(text.get(), i, &key, &value) != GYRF_OK)
            break;
        rec.preamble[key] = value;
    }
    if (rate > 0.0)
        rec.rate_hz = rate;
    const LineMap lines(text, rows);
    for (std::size_t k = 0; k < columns; ++k) {
        const char *name = nullptr;
        int accel = 0;
        const double *values = nullptr;
        gyrf_recording_column(text.get(), k, &name, &accel, &values);
        Series s;
        s.file = path;
        s.column = name;
        s.unit = accel ? "m/s^2" : "";
        s.values = Samples(text, values, rows);
        s.lines = lines;
        s.preamble = rec.preamble;
        s.rate_hz = rec.rate_hz;
        rec.axes.push_back(std::move(s));
    }
    std::size_t cells = 0;
    gyrf_recording_header(text.get(), 0, nullptr, &cells);
    for (std::size_t i = 0; i < cells; ++i) {
        const char *name = nullptr;
        gyrf_recording_header(text.get(), i, &name, nullptr);
        rec.header.emplace_back(name);
    }
    const double *t = nullptr;
    const char *time_name = nullptr;
    gyrf_recording_time(text.get(), &t, &time_name);
    rec.time_column = time_name;
    if (t != nullptr) {
        rec.time_s = Samples(text, t, rows);
        TimeGrid grid;
        grid.quality.struct_size = sizeof grid.quality;
        std::size_t count = 0;
        if (gyrf_recording_stamp_quality(text.get(), &grid.quality, nullptr, 0, &count) == GYRF_OK) {
            std::vector<gyrf_stamp_hole> holes(count);
            gyrf_recording_stamp_quality(text.get(), &grid.quality, holes.data(), holes.size(), &count);
            grid.period_s = 1.0 / grid.quality.rate_hz;
            for (const gyrf_stamp_hole &h : holes)
                grid.holes.emplace_back(static_cast<std::size_t>(h.index), h.periods);
            apply_time_grid(rec, grid);
        }
    }
    const char *notes = nullptr;
    if (gyrf_recording_notes(text.get(), &notes) == GYRF_OK && *notes)
        std::cerr << "gyrf: warning: " << notes << "\n";
    return rec;
}

Recording read_recording(const std::string &path, const std::string &columns, const std::string &time_column,
                         double scale, const BagChoice &bag)
{
    if (path != "-" && is_bag_path(path)) {
        if (!time_column.empty())
            throw InputError(path + ": --time-column: a bag's samples carry their own stamps (the messages' header stamps)");
        return read_bag_recording(path, columns, scale, bag);
    }
    TextChoice choice;
    choice.columns = columns;
    choice.time_column = time_column;
    choice.scale = scale;
    return read_text(path, choice);
}

std::vector<std::string> read_header(const std::string &path)
{
    return read_text(path, TextChoice{}).header;
}

Series read_series(const std::string &path, const std::string &column, double scale)
{
    if (column.find(',') != std::string::npos)
        throw InputError("--column: this command takes one column, got \"" + column + "\"");
    Recording r = read_recording(path, column, "", scale);
    return std::move(r.axes.front());
}

} // namespace gyrf_tool
