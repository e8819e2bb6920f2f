#include "time/stamp_figures.hpp"

namespace gyrf::core {

nlohmann::json stamp_figures_json(const StampFigures &q)
{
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
            {"host_bursts", q.bursts},
            {"sequence_counter", q.sequence}};
}

} // namespace gyrf::core
