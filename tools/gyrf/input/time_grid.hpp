// The sample grid behind a column of time stamps, from the library's one
// estimator (gyrf_stamp_grid_fit_s, gyrf-time.h): the tool's view of it.
#pragma once

#include <gyrf/gyrf.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace gyrf_tool {

struct TimeGrid {
    double period_s = 0.0; // least-squares sample period over the whole record
    // (row, n): n grid periods without a stamp just before row `row` (0-based
    // rows of the stamp vector), ascending by row: the time line's holes.
    std::vector<std::pair<std::size_t, std::uint64_t>> holes;
    gyrf_stamp_quality quality{}; // the library's figures (gaps, missing, jitter, late, stalls)
};

// A stamp series that no one-rate grid explains; row is the 0-based row at fault.
class TimeStampError : public std::runtime_error {
public:
    TimeStampError(std::size_t row_at_fault, const std::string &what)
        : std::runtime_error(what), row(row_at_fault)
    {
    }
    std::size_t row;
};

// Fits the grid to the n stamps t in seconds (non-decreasing; equal stamps allowed),
// seq (may be empty) a message counter per stamp. Throws TimeStampError for
// a stamp that goes back, a series spanning no time and a rate change.
TimeGrid fit_time_grid(const double *t, std::size_t n, const std::vector<std::uint64_t> &seq = {});

} // namespace gyrf_tool
