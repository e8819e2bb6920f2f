// A text recording read whole: CSV, TSV, semicolon or whitespace separated;
// '#' comment lines; an optional `key,value` preamble (`Fs,100`); an optional
// header row; gzip files inflated on the way (zlib); "-" for standard input.
// The rows after the first data row of a regular file go through the block
// pipeline (block_pipeline.hpp: one reading thread, parsing threads, rows
// appended in file order). With a time column the stamps are fitted to the
// sample grid (time/stamp_grid.hpp) at once, so a file no one-rate grid
// explains is refused naming its line. The one text reader of the project:
// the C API (gyrf-recording.h), and through it the tool and the bindings.
#pragma once

#include "time/stamp_grid.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gyrf::core::text {

struct TextOptions {
    // "" for the first numeric column, else a comma-separated list of 0-based
    // indices and header names ("gx,gy,gz").
    std::string columns;
    std::string time_column;   // "" none, else one index or name (seconds)
    std::string accel_columns; // "" none; read after `columns`, scaled by accel_scale
    double scale = 1.0, accel_scale = 1.0;
    bool regular_file_only = false; // refuse FIFOs, sockets and devices (never block on a writer)
};

struct TextColumn {
    std::string name;        // the header's name, or "column N"
    std::size_t index = 0;   // 0-based column of the file
    bool accel = false;      // one of accel_columns
    std::vector<double> values; // scaled, finite
};

// Samples on consecutive lines: sample first_sample is on 1-based line first_line.
struct LineRun {
    std::size_t first_sample = 0, first_line = 0;
};

struct TextRecording {
    std::string file;
    std::vector<TextColumn> axes;                              // columns, then accel_columns
    std::vector<std::string> header;                           // the header row's cells; empty without one
    std::vector<std::pair<std::string, std::string>> preamble; // key, value in file order (a key once: its last value)
    double rate_hz = 0.0;                                      // from an Fs/rate/rate_hz/sample_rate/sampling_frequency entry; 0 none
    std::string time_column;                                   // "" without one
    std::vector<double> time_s;                                // one stamp per row, with a time column
    bool has_grid = false;                                     // a time column of at least two stamps
    StampGrid grid;                                            // its sample grid
    std::vector<LineRun> lines;                                // ascending; the line of every sample
    std::string notes;                                         // a warning: a gzip stream cut short ("" none)

    std::size_t rows() const { return axes.empty() ? 0 : axes[0].values.size(); }
    // The 1-based line of sample i (i < rows()).
    std::size_t line_of(std::size_t sample) const;
};

// Reads path. Throws Error: io (cannot open), bad_data (a malformed row, a
// binary file, no data rows, stamps no grid explains: the message names the
// file and the line), invalid_argument (a column that is not there, an empty
// name in the list, a column chosen twice).
TextRecording read_text_recording(const std::string &path, const TextOptions &options);

} // namespace gyrf::core::text
