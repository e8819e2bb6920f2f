#include "time_grid.hpp"

namespace gyrf_tool {

TimeGrid fit_time_grid(const double *t, std::size_t n, const std::vector<std::uint64_t> &seq)
{
    TimeGrid grid;
    grid.quality.struct_size = sizeof grid.quality;
    const std::uint64_t *s = seq.size() == n ? seq.data() : nullptr;
    std::size_t count = 0;
    gyrf_status st = gyrf_stamp_grid_fit_s(t, s, n, &grid.quality, nullptr, 0, &count);
    std::vector<gyrf_stamp_hole> holes(count);
    if (st == GYRF_OK && count > 0)
        st = gyrf_stamp_grid_fit_s(t, s, n, &grid.quality, holes.data(), holes.size(), &count);
    if (st != GYRF_OK)
        throw TimeStampError(static_cast<std::size_t>(grid.quality.fault_index), gyrf_stamp_grid_error());
    grid.period_s = 1.0 / grid.quality.rate_hz;
    for (const gyrf_stamp_hole &h : holes)
        grid.holes.emplace_back(static_cast<std::size_t>(h.index), h.periods);
    return grid;
}

} // namespace gyrf_tool
