// Reading one gyro axis from a text recording: CSV, TSV, semicolon or
// whitespace separated; '#' comment lines; an optional `key,value` preamble
// (e.g. `Fs,100`); an optional header row; gzip-compressed files read directly
// (zlib); "-" for standard input. Every failure names the file and line.
#pragma once

#include <gyrf/gyrf.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gyrf_tool {

// A bad-input failure; what() is the complete message, e.g.
// `data.csv:1234: not a number: "1.2.3"`.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The source line of each sample: for a bag, runs of samples on
// consecutive message numbers (a few words instead of one per sample); for
// a text recording, the library's handle asked (gyrf_recording_line), kept
// alive by this map. lines[i] is the 1-based line of sample i.
class LineMap {
public:
    LineMap() = default;
    // The lines of a text recording's `rows` samples.
    LineMap(std::shared_ptr<const gyrf_recording> text, std::size_t rows) : text_(std::move(text)), count_(rows) {}

    void push_back(std::size_t line)
    {
        if (runs_.empty() || line != last_ + 1)
            runs_.push_back({count_, line});
        last_ = line;
        ++count_;
    }
    std::size_t operator[](std::size_t sample) const
    {
        if (text_) {
            std::size_t line = 0;
            gyrf_recording_line(text_.get(), sample, &line);
            return line;
        }
        std::size_t lo = 0, hi = runs_.size(); // last run starting at or before sample
        while (hi - lo > 1) {
            const std::size_t mid = lo + (hi - lo) / 2;
            (runs_[mid].first_sample <= sample ? lo : hi) = mid;
        }
        return runs_[lo].first_line + (sample - runs_[lo].first_sample);
    }
    std::size_t size() const { return count_; }
    bool empty() const { return count_ == 0; }

private:
    struct Run {
        std::size_t first_sample, first_line;
    };
    std::shared_ptr<const gyrf_recording> text_;
    std::vector<Run> runs_;
    std::size_t last_ = 0, count_ = 0;
};

// A column of samples: its own storage (a bag's, a simulation's) or a view
// of a text recording's column in the library's handle (gyrf_recording),
// kept alive by the view: a 1e7-row file is not copied once more. Read like
// a std::vector<double>; writing to a view first copies it (copy on write).
class Samples {
public:
    Samples() = default;
    // A view of n values owned by `keep` (a gyrf_recording, for example).
    Samples(std::shared_ptr<const void> keep, const double *view, std::size_t n)
        : keep_(std::move(keep)), view_(view), n_(n)
    {
    }
    const double *data() const { return view_ ? view_ : own_.data(); }
    std::size_t size() const { return view_ ? n_ : own_.size(); }
    bool empty() const { return size() == 0; }
    double operator[](std::size_t i) const { return data()[i]; }
    double front() const { return data()[0]; }
    double back() const { return data()[size() - 1]; }
    const double *begin() const { return data(); }
    const double *end() const { return data() + size(); }
    // Writing: a view becomes a copy first.
    double *begin() { return owned().data(); }
    double *end() { return owned().data() + own_.size(); }
    double &operator[](std::size_t i) { return owned()[i]; }
    void push_back(double v) { owned().push_back(v); }
    void reserve(std::size_t n) { owned().reserve(n); }
    template <class It>
    void assign(It first, It last)
    {
        release();
        own_.assign(first, last);
    }
    operator std::vector<double>() const { return std::vector<double>(begin(), end()); }

private:
    std::vector<double> &owned()
    {
        if (view_) {
            own_.assign(view_, view_ + n_);
            release();
        }
        return own_;
    }
    void release()
    {
        keep_.reset();
        view_ = nullptr;
        n_ = 0;
    }
    std::shared_ptr<const void> keep_;
    const double *view_ = nullptr;
    std::size_t n_ = 0;
    std::vector<double> own_;
};

struct Series {
    std::string file;                          // as given ("-" for stdin)
    std::string unit;                          // "" (the --units option's), or the source's ("rad/s", "m/s^2")
    std::string column;                        // header name, or "column N"
    std::size_t column_index = 0;              // 0-based
    Samples values;                            // scaled samples, finite
    LineMap lines;                             // 1-based source line of each sample
    std::map<std::string, std::string> preamble; // key -> value, in file order of keys
    std::optional<double> rate_hz;             // from an `Fs`/`rate`/`sample_rate` preamble entry
    std::string row_name = "line";             // what `lines` numbers: "line", or "message" for a bag
};

// A recording of one or more axes read together: every axis has the same
// rows. With a time column the rate and the gaps come from the sample grid
// fitted to the stamps (time_grid.hpp): bursts of host stamps are not gaps.
struct Recording {
    std::string file;
    std::vector<Series> axes;                    // in the order asked for
    std::vector<std::string> header;             // a text file's header row (empty without one)
    std::map<std::string, std::string> preamble;
    std::optional<double> rate_hz;               // from the preamble
    std::string time_column;                     // "" without one
    Samples time_s;                              // one stamp per row (with a time column)
    std::optional<double> time_rate_hz;          // 1 / the grid's least-squares period
    // Gaps: holes of the time line with samples lost (a bag's header.seq
    // tells them from stalls of the sensor; without a counter every hole).
    std::size_t gaps = 0, missing_samples = 0, largest_gap = 0, largest_gap_line = 0;
    // Every hole of the time line, lost samples and stalls alike (the
    // filters step through them): (row, grid periods before it).
    std::vector<std::pair<std::size_t, std::uint64_t>> gap_rows;
    double time_jitter_s = 0.0;                  // largest stamp offset from the grid
    // The stamp grid's figures (gyrf-time.h); struct_size 0 without stamps.
    gyrf_stamp_quality stamp_quality{};
    std::string row_name = "line";               // what LineMap numbers: "line", or "message" for a bag
    // A bag's: stamps that went back or repeated the previous one, and every
    // channel its topic offers (name, unit), chosen or not.
    std::uint64_t stamps_back = 0, stamps_repeated = 0;
    std::vector<std::pair<std::string, std::string>> channels;
    // A bag's notes: where its index or summary disagreed with what was read.
    std::vector<std::string> notes;
};

// Which topic of a bag to read (--topic; "" the only IMU topic) and, for a
// vendor type, the gyro vector's field (--field; "" automatic).
struct BagChoice {
    std::string topic, field;
    long topic_index = -1; // >= 0: the topic by its place in gyrf_bag_topics' list (topic "")
    bool quiet = false;    // no notes and summary line on stderr (gyrf info prints them in its listing)
};

// How to read a text recording (gyrf_recording_options).
struct TextChoice {
    std::string columns, time_column, accel_columns;
    double scale = 1.0, accel_scale = 1.0;
    bool regular_file_only = false;
};
// A text recording through the library's reader (gyrf-recording.h); a
// gzip stream cut short is warned about on stderr. Throws InputError with
// the library's message.
Recording read_text(const std::string &path, const TextChoice &choice);

// columns: "" for the first numeric column, or a comma-separated list of
// 0-based indices and header names ("gx,gy,gz"). time_column: "" or one index
// or name. A bag (MCAP, ROS 1, ROS 2: bag_input.hpp) is read as one, with
// `bag` choosing its topic. Throws InputError naming the file and line.
Recording read_recording(const std::string &path, const std::string &columns, const std::string &time_column,
                         double scale, const BagChoice &bag = {});

// A recording as the input options describe it: --column (the gyro axes,
// scaled by `scale`, in --units) then --accel-column (accelerometer axes,
// scaled by --accel-scale, unit m/s^2). Throws InputError.
struct InputOptions;
Recording read_input(const InputOptions &in, double scale);

// The rate and gaps of r.time_s from the sample grid fitted to it (time_grid.hpp);
// a series no one-rate grid explains is an InputError naming the row.
void analyse_time(Recording &r);
// The grid's rate, gaps, holes and quality into r (one mapping for text
// columns and bags).
struct TimeGrid;
void apply_time_grid(Recording &r, const TimeGrid &grid);

// One axis only (column: "" for the first numeric column, digits for a 0-based index, else a
// header name. scale multiplies every value.
Series read_series(const std::string &path, const std::string &column, double scale);

// The header row of a recording (its cells), or empty when it has none
// (the file read through the library's reader). Not for "-".
std::vector<std::string> read_header(const std::string &path);

// Parses a scale factor: a number ("0.05") or a ratio ("1/131").
// Throws InputError naming the option on anything else.
double parse_scale(const std::string &text);

} // namespace gyrf_tool
