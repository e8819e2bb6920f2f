// The figures of a stamp grid as a record keeps them (gyrf_stamp_quality's
// fields, without the fit), and their one JSON form: the "stamps" object of
// every JSON the project writes (gyrf imu's summary, gyrf_stamp_quality_json
// and through it every command of the tool).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>

namespace gyrf::core {

struct StampFigures {
    double rate_hz = 0.0, jitter_rms = 0.0, jitter_max_s = 0.0, longest_step_s = 0.0, longest_stall_s = 0.0;
    std::uint64_t late = 0, gaps = 0, missing = 0, largest_gap = 0, stalls = 0, stall_periods = 0;
    bool bursts = false, sequence = false;
};

// {"rate_hz", "jitter_rms_periods", "jitter_max_s", "late_stamps",
//  "longest_step_s", "gaps", "missing_samples", "largest_gap_samples",
//  "stalls", "stall_periods", "longest_stall_s", "host_bursts", "sequence_counter"}
nlohmann::json stamp_figures_json(const StampFigures &q);

} // namespace gyrf::core
