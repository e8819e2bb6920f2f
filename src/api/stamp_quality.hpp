// The C struct gyrf_stamp_quality filled from the core's stamp grid: one
// mapping for gyrf_stamp_grid_fit* (time.cpp) and gyrf_source_stamp_quality.
#pragma once

#include "gyrf/gyrf-time.h"
#include "time/stamp_figures.hpp"
#include "time/stamp_grid.hpp"

#include <cstddef>

namespace gyrf::api {

// Every field but struct_size, which stays the caller's.
inline void to_quality(const core::StampGrid &g, std::size_t n, gyrf_stamp_quality &q)
{
    q.samples = n;
    q.rate_hz = 1.0 / g.period_s;
    q.jitter_rms = g.jitter_rms;
    q.jitter_max_s = g.jitter_max_s;
    q.late = g.late;
    q.longest_step_s = g.longest_step_s;
    q.gaps = g.gaps;
    q.missing = g.missing;
    q.largest_gap = g.largest_gap;
    q.largest_gap_index = g.largest_gap_row;
    q.stalls = g.stalls;
    q.stall_periods = g.stall_periods;
    q.longest_stall_s = g.longest_stall_s;
    q.bursts = g.bursts ? 1 : 0;
    q.sequence = g.sequence ? 1 : 0;
    q.fault_index = 0;
}

// The figures a record keeps of q (gyrf_imu_record's stamps, gyrf_stamp_quality_json).
inline core::StampFigures figures_of(const gyrf_stamp_quality &q)
{
    core::StampFigures f;
    f.rate_hz = q.rate_hz;
    f.jitter_rms = q.jitter_rms;
    f.jitter_max_s = q.jitter_max_s;
    f.late = q.late;
    f.longest_step_s = q.longest_step_s;
    f.gaps = q.gaps;
    f.missing = q.missing;
    f.largest_gap = q.largest_gap;
    f.stalls = q.stalls;
    f.stall_periods = q.stall_periods;
    f.longest_stall_s = q.longest_stall_s;
    f.bursts = q.bursts != 0;
    f.sequence = q.sequence != 0;
    return f;
}

} // namespace gyrf::api
