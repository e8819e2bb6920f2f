// C API of the stamp grid (gyrf-time.h) over core/time/stamp_grid.
#include "gyrf/gyrf-time.h"

#include "guard.hpp"
#include "stamp_quality.hpp"
#include "time/stamp_grid.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>

using namespace gyrf;

namespace {

thread_local char g_grid_error[api::kMessageSize] = "";

template <class T, class Fit>
gyrf_status fit_any(const T *t, const uint64_t *seq, size_t n, gyrf_stamp_quality *quality, gyrf_stamp_hole *holes,
                    size_t hole_capacity, size_t *hole_count, Fit fit)
{
    g_grid_error[0] = '\0';
    if (!t || !quality || quality->struct_size < sizeof(gyrf_stamp_quality)) {
        api::set_message(g_grid_error, "t and quality must not be NULL, quality->struct_size = sizeof(gyrf_stamp_quality)");
        return GYRF_E_INVALID_ARG;
    }
    if (n < 2) {
        api::set_message(g_grid_error, "at least two time stamps are needed");
        return GYRF_E_NOT_ENOUGH_DATA;
    }
    std::size_t fault = 0;
    try {
        const core::StampGrid g = fit(t, seq, n, &fault);
        api::to_quality(g, n, *quality);
        for (std::size_t i = 0; holes && i < std::min(hole_capacity, g.holes.size()); ++i)
            holes[i] = gyrf_stamp_hole{g.holes[i].row, g.holes[i].periods, g.holes[i].lost};
        if (hole_count)
            *hole_count = g.holes.size();
        return GYRF_OK;
    } catch (...) {
        const gyrf_status s = api::map_current_exception(g_grid_error);
        if (s == GYRF_E_BAD_DATA)
            quality->fault_index = fault;
        return s;
    }
}

} // namespace

extern "C" GYRF_API gyrf_status gyrf_stamp_grid_fit(const int64_t *t_ns, const uint64_t *seq, size_t n,
                                                    gyrf_stamp_quality *quality, gyrf_stamp_hole *holes,
                                                    size_t hole_capacity, size_t *hole_count) noexcept
{
    return fit_any(t_ns, seq, n, quality, holes, hole_capacity, hole_count, core::fit_stamp_grid_ns);
}

extern "C" GYRF_API gyrf_status gyrf_stamp_grid_fit_s(const double *t_s, const uint64_t *seq, size_t n,
                                                      gyrf_stamp_quality *quality, gyrf_stamp_hole *holes,
                                                      size_t hole_capacity, size_t *hole_count) noexcept
{
    return fit_any(t_s, seq, n, quality, holes, hole_capacity, hole_count, core::fit_stamp_grid);
}

extern "C" GYRF_API const char *gyrf_stamp_grid_error(void) noexcept
{ return g_grid_error; }

extern "C" GYRF_API gyrf_status gyrf_stamp_quality_json(const gyrf_stamp_quality *quality, char *out, size_t capacity,
                                                        size_t *length) noexcept
{
    if (quality == nullptr || length == nullptr || quality->struct_size < sizeof(gyrf_stamp_quality))
        return GYRF_E_INVALID_ARG;
    return api::guard_stateless([&] {
        const std::string text = core::stamp_figures_json(api::figures_of(*quality)).dump();
        *length = text.size();
        if (out != nullptr && capacity > text.size())
            std::memcpy(out, text.c_str(), text.size() + 1);
    });
}
