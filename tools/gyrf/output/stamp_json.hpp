// The time stamps' figures as JSON, one form for `gyrf info --json` and for
// every command's JSON (key "stamps"): null for a recording without stamps.
#pragma once

#include "input.hpp"

#include <nlohmann/json.hpp>

namespace gyrf_tool {

inline nlohmann::json stamp_json(const Recording &r)
{
    const gyrf_stamp_quality &q = r.stamp_quality;
    if (q.struct_size == 0)
        return nullptr;
    return {{"rate_hz", q.rate_hz},
            {"jitter_rms_periods", q.jitter_rms},
            {"jitter_max_s", q.jitter_max_s},
            {"late_stamps", q.late},
            {"longest_step_s", q.longest_step_s},
            {"gaps", q.gaps},
            {"missing_samples", q.missing},
            {"largest_gap_samples", q.largest_gap},
            {"stalls", q.stalls},
            {"stall_periods", q.stall_periods},
            {"longest_stall_s", q.longest_stall_s},
            {"host_bursts", q.bursts != 0},
            {"sequence_counter", q.sequence != 0}};
}

// j with "stamps" added (a one-axis result).
inline nlohmann::json with_stamps(nlohmann::json j, const Recording &r)
{
    j["stamps"] = stamp_json(r);
    return j;
}

} // namespace gyrf_tool
