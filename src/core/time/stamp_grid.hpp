// The sample grid behind a series of time stamps: one sample period, and the
// holes where the grid has no stamp, told apart as samples lost in transport
// (a sequence counter jumps, or there is no counter) and stalls of the sensor
// (the counter runs on); with the stamps' quality against the grid. One
// implementation for every reader: the C API (gyrf_stamp_grid_fit), the
// bag source, the tool and the bindings. See stamp_grid.cpp for the method.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gyrf::core {

struct StampHole {
    std::size_t row = 0;        // the stamp just after the hole (0-based)
    std::uint64_t periods = 0;  // grid periods with no stamp
    std::uint64_t lost = 0;     // of them, samples lost in transport
};

struct StampGrid {
    double period_s = 0.0;      // least-squares period of the stamps against their grid indices
    double origin_s = 0.0;      // fitted stamp of grid index 0, relative to the first stamp
    std::vector<StampHole> holes; // ascending by row
    std::uint64_t gaps = 0, missing = 0;          // holes with lost samples, and the samples lost
    std::uint64_t largest_gap = 0;                // samples lost in the largest gap
    std::size_t largest_gap_row = 0;              // the stamp after it
    std::uint64_t stalls = 0, stall_periods = 0;  // holes with nothing lost (a counter shows it)
    double longest_stall_s = 0.0;                 // the longest of those, s (0 without a counter)
    double longest_step_s = 0.0;                  // the longest time between two stamps, s
    double jitter_rms = 0.0;                      // rms distance from the grid, in periods
    double jitter_max_s = 0.0;                    // largest distance from the grid, s
    std::uint64_t late = 0;                       // stamps > 1/2 period later than the typical offset
    bool bursts = false;                          // host stamps of buffered bursts (latency-floor method)
    bool sequence = false;                        // a sequence counter told losses from stalls
};

// Fits the grid to n stamps in seconds, t[k] relative to any origin
// (non-decreasing; equal stamps allowed, as a coarse clock gives them);
// seq (may be null) the sensor's or driver's message counter, one per
// stamp: a jump of j > 1 is j - 1 samples lost; a counter that goes back or
// repeats says nothing for that step. O(n log n). Throws core::Error
// (bad_data) naming the 0-based stamp at fault, in `fault_row`, for a stamp
// that goes back, a series spanning no time, and a change of rate (a run of
// 64 steps whose median is off the record's by more than 40 %); every other
// monotonic series gets a grid, however irregular.
StampGrid fit_stamp_grid(const double *t, const std::uint64_t *seq, std::size_t n, std::size_t *fault_row);

// As fit_stamp_grid, for integer ns stamps (exact differences, no overflow
// for any int64 pair).
StampGrid fit_stamp_grid_ns(const std::int64_t *t_ns, const std::uint64_t *seq, std::size_t n, std::size_t *fault_row);

} // namespace gyrf::core
