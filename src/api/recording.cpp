// C shim of gyrf-recording.h over the core's text reader (text/text_recording.hpp).
#include "gyrf/gyrf-recording.h"

#include "api/guard.hpp"
#include "api/stamp_quality.hpp"
#include "text/text_recording.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace core = gyrf::core;
using gyrf::api::guard;

namespace {
constexpr std::uint32_t kTagRecording = 0x67797263u; // "gyrc"

// Open failures name the file and the header's columns: longer than a
// handle's message field, so the thread's own buffer is larger.
constexpr std::size_t kOpenErrorSize = 4096;
thread_local char g_open_error[kOpenErrorSize] = "";

void set_open_error(const char *text) noexcept
{
    std::snprintf(g_open_error, kOpenErrorSize, "%s", text);
}

[[noreturn]] void invalid(const std::string &what)
{
    core::fail(core::ErrorKind::invalid_argument, what);
}
} // namespace

struct gyrf_recording : gyrf::api::HandleBase {
    gyrf_recording() : HandleBase(kTagRecording) {}
    core::text::TextRecording rec;
};

extern "C" GYRF_API gyrf_status gyrf_recording_open(gyrf_recording **out, const char *path,
                                                    const gyrf_recording_options *opts) noexcept
{
    g_open_error[0] = '\0';
    if (out == nullptr || path == nullptr) {
        set_open_error("out and path must not be NULL");
        return GYRF_E_INVALID_ARG;
    }
    *out = nullptr;
    std::unique_ptr<gyrf_recording> r;
    try {
        core::text::TextOptions o;
        if (opts != nullptr) {
            if (opts->struct_size < sizeof(gyrf_recording_options))
                invalid("gyrf_recording_options: struct_size too small");
            o.columns = opts->columns ? opts->columns : "";
            o.time_column = opts->time_column ? opts->time_column : "";
            o.accel_columns = opts->accel_columns ? opts->accel_columns : "";
            o.scale = opts->scale == 0.0 ? 1.0 : opts->scale;
            o.accel_scale = opts->accel_scale == 0.0 ? 1.0 : opts->accel_scale;
            o.regular_file_only = opts->regular_file_only != 0;
            if (!std::isfinite(o.scale) || !std::isfinite(o.accel_scale))
                invalid("scale and accel_scale must be finite");
        }
        r = std::make_unique<gyrf_recording>();
        r->rec = core::text::read_text_recording(path, o);
    } catch (...) {
        char message[kOpenErrorSize];
        const gyrf_status st = [&]() noexcept {
            try {
                throw;
            } catch (const core::Error &e) {
                std::snprintf(message, sizeof message, "%s", e.what());
                return gyrf::api::status_of(e.kind());
            } catch (...) {
                return gyrf::api::map_current_exception(message);
            }
        }();
        set_open_error(message);
        return st;
    }
    *out = r.release();
    return GYRF_OK;
}

extern "C" GYRF_API const char *gyrf_recording_open_error(void) noexcept
{
    return g_open_error;
}

// Read-only calls keep no message (the handle is shared between threads).
template <class F>
static gyrf_status read_only(const gyrf_recording *r, F &&body) noexcept
{
    if (r == nullptr || r->tag != kTagRecording)
        return GYRF_E_INVALID_ARG;
    return gyrf::api::guard_stateless(body);
}

extern "C" GYRF_API gyrf_status gyrf_recording_info(const gyrf_recording *r, size_t *rows, size_t *columns,
                                                    double *rate_hz, int *has_time) noexcept
{
    return read_only(r, [&] {
        if (rows)
            *rows = r->rec.rows();
        if (columns)
            *columns = r->rec.axes.size();
        if (rate_hz)
            *rate_hz = r->rec.rate_hz;
        if (has_time)
            *has_time = r->rec.time_column.empty() ? 0 : 1;
    });
}

extern "C" GYRF_API gyrf_status gyrf_recording_column(const gyrf_recording *r, size_t k, const char **name,
                                                      int *accel, const double **values) noexcept
{
    if (r == nullptr || r->tag != kTagRecording || k >= r->rec.axes.size())
        return GYRF_E_INVALID_ARG;
    const core::text::TextColumn &c = r->rec.axes[k];
    if (name)
        *name = c.name.c_str();
    if (accel)
        *accel = c.accel ? 1 : 0;
    if (values)
        *values = c.values.data();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_recording_time(const gyrf_recording *r, const double **t_s,
                                                    const char **name) noexcept
{
    if (r == nullptr || r->tag != kTagRecording)
        return GYRF_E_INVALID_ARG;
    if (t_s)
        *t_s = r->rec.time_column.empty() ? nullptr : r->rec.time_s.data();
    if (name)
        *name = r->rec.time_column.c_str();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_recording_line(const gyrf_recording *r, size_t row, size_t *line) noexcept
{
    if (r == nullptr || r->tag != kTagRecording || line == nullptr || row >= r->rec.rows())
        return GYRF_E_INVALID_ARG;
    *line = r->rec.line_of(row);
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_recording_preamble(const gyrf_recording *r, size_t i, const char **key,
                                                        const char **value) noexcept
{
    if (r == nullptr || r->tag != kTagRecording || i >= r->rec.preamble.size())
        return GYRF_E_INVALID_ARG;
    if (key)
        *key = r->rec.preamble[i].first.c_str();
    if (value)
        *value = r->rec.preamble[i].second.c_str();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_recording_header(const gyrf_recording *r, size_t i, const char **name,
                                                      size_t *count) noexcept
{
    if (r == nullptr || r->tag != kTagRecording || (name != nullptr && i >= r->rec.header.size()))
        return GYRF_E_INVALID_ARG;
    if (name)
        *name = r->rec.header[i].c_str();
    if (count)
        *count = r->rec.header.size();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_recording_stamp_quality(const gyrf_recording *r, gyrf_stamp_quality *quality,
                                                             gyrf_stamp_hole *holes, size_t hole_capacity,
                                                             size_t *hole_count) noexcept
{
    if (r == nullptr || r->tag != kTagRecording || quality == nullptr ||
        quality->struct_size < sizeof(gyrf_stamp_quality))
        return GYRF_E_INVALID_ARG;
    if (!r->rec.has_grid)
        return GYRF_E_NOT_ENOUGH_DATA;
    const core::StampGrid &g = r->rec.grid;
    gyrf::api::to_quality(g, r->rec.time_s.size(), *quality);
    if (holes)
        for (std::size_t i = 0; i < hole_capacity && i < g.holes.size(); ++i)
            holes[i] = {g.holes[i].row, g.holes[i].periods, g.holes[i].lost};
    if (hole_count)
        *hole_count = g.holes.size();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_recording_notes(const gyrf_recording *r, const char **text) noexcept
{
    if (r == nullptr || r->tag != kTagRecording || text == nullptr)
        return GYRF_E_INVALID_ARG;
    *text = r->rec.notes.c_str();
    return GYRF_OK;
}

extern "C" GYRF_API void gyrf_recording_close(gyrf_recording *r) noexcept
{
    gyrf::api::destroy_handle<kTagRecording>(r);
}
