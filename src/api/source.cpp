// extern "C" shim of gyrf-source.h: argument checks and error mapping around
// core::Source (URI parsing and the transports live in core/source).
#include "gyrf/gyrf-source.h"

#include "api/guard.hpp"
#include "bag/bag_formats.hpp"
#include "api/stamp_quality.hpp"
#include "source/decode/protocols.hpp"
#include "source/device/iio_device.hpp"
#include "source/source.hpp"
#include "util/error.hpp"

#if GYRF_HAVE_BAGS
#include "bag/imu_reader.hpp"
#include "bag/open_bag.hpp"
#endif

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace core = gyrf::core;
using gyrf::api::guard;
using gyrf::api::guard_stateless;

namespace {
constexpr std::uint32_t kTagSource = 0x67797372u; // "gysr"

thread_local char g_open_error[gyrf::api::kMessageSize] = "";
} // namespace

struct gyrf_source : gyrf::api::HandleBase {
    gyrf_source() : HandleBase(kTagSource) {}
    std::unique_ptr<core::Source> src;
    std::vector<std::int64_t> stamps; // gyrf_source_read's ns stamps before conversion
    std::string notes;                // gyrf_source_notes' text
};

extern "C" GYRF_API gyrf_status gyrf_source_open(gyrf_source **out, const char *uri) noexcept
{
    g_open_error[0] = '\0';
    if (out == nullptr || uri == nullptr) {
        gyrf::api::set_message(g_open_error, "out and uri must not be NULL");
        return GYRF_E_INVALID_ARG;
    }
    *out = nullptr;
    std::unique_ptr<gyrf_source> s;
    const gyrf_status st = [&]() noexcept {
        try {
            s = std::make_unique<gyrf_source>();
            s->src = std::make_unique<core::Source>(uri);
            return GYRF_OK;
        } catch (...) {
            return gyrf::api::map_current_exception(g_open_error);
        }
    }();
    if (st == GYRF_OK)
        *out = s.release();
    return st;
}

extern "C" GYRF_API const char *gyrf_source_open_error(void) noexcept
{ return g_open_error; }

extern "C" GYRF_API gyrf_status gyrf_source_info(const gyrf_source *s, size_t *axes, double *rate_hz, const char **unit) noexcept
{
    gyrf_source *h = const_cast<gyrf_source *>(s); // only the message is written
    return guard<kTagSource>(h, [&] {
        if (axes)
            *axes = h->src->axes();
        if (rate_hz)
            *rate_hz = h->src->rate_hz();
        if (unit)
            *unit = h->src->unit();
    });
}

extern "C" GYRF_API gyrf_status gyrf_source_read(gyrf_source *s, double *t_s, double *values, size_t capacity,
                                                 size_t *count, int timeout_ms) noexcept
{
    return guard<kTagSource>(s, [&] {
        if (!t_s || !values || !count)
            core::fail(core::ErrorKind::invalid_argument, "t_s, values and count must not be NULL");
        *count = 0;
        // The stamps are read in ns into the caller's seconds array, in place:
        // an int64 and a double have the same size.
        static_assert(sizeof(std::int64_t) == sizeof(double), "in-place stamp conversion");
        std::vector<std::int64_t> &ns = s->stamps;
        ns.resize(capacity);
        const std::size_t n = s->src->read(ns.data(), values, capacity, timeout_ms);
        for (std::size_t i = 0; i < n; ++i)
            t_s[i] = static_cast<double>(ns[i]) * 1e-9;
        *count = n;
    });
}

extern "C" GYRF_API gyrf_status gyrf_source_read_ns(gyrf_source *s, int64_t *t_ns, double *values, size_t capacity,
                                                    size_t *count, int timeout_ms) noexcept
{
    return guard<kTagSource>(s, [&] {
        if (!t_ns || !values || !count)
            core::fail(core::ErrorKind::invalid_argument, "t_ns, values and count must not be NULL");
        *count = 0;
        *count = s->src->read(t_ns, values, capacity, timeout_ms);
    });
}

extern "C" GYRF_API gyrf_status gyrf_source_channel(const gyrf_source *s, size_t index, const char **name,
                                                    const char **unit) noexcept
{
    gyrf_source *h = const_cast<gyrf_source *>(s);
    return guard<kTagSource>(h, [&] {
        if (index >= h->src->axes())
            core::fail(core::ErrorKind::invalid_argument,
                       "channel " + std::to_string(index) + " of a source with " + std::to_string(h->src->axes()));
        if (name)
            *name = h->src->channel_name(index).c_str();
        if (unit)
            *unit = h->src->channel_unit(index);
    });
}

extern "C" GYRF_API gyrf_status gyrf_source_ended(const gyrf_source *s, int *ended) noexcept
{
    gyrf_source *h = const_cast<gyrf_source *>(s);
    return guard<kTagSource>(h, [&] {
        if (!ended)
            core::fail(core::ErrorKind::invalid_argument, "ended must not be NULL");
        *ended = h->src->ended() ? 1 : 0;
    });
}

extern "C" GYRF_API gyrf_status gyrf_source_stamp_stats(const gyrf_source *s, uint64_t *out_of_order,
                                                        uint64_t *duplicates) noexcept
{
    gyrf_source *h = const_cast<gyrf_source *>(s);
    return guard<kTagSource>(h, [&] {
        if (out_of_order)
            *out_of_order = h->src->out_of_order();
        if (duplicates)
            *duplicates = h->src->duplicates();
    });
}

extern "C" GYRF_API gyrf_status gyrf_source_notes(const gyrf_source *s, const char **text) noexcept
{
    gyrf_source *h = const_cast<gyrf_source *>(s);
    return guard<kTagSource>(h, [&] {
        if (text == nullptr)
            gyrf::core::fail(gyrf::core::ErrorKind::invalid_argument, "text must not be NULL");
        h->notes = h->src->notes();
        *text = h->notes.c_str();
    });
}

extern "C" GYRF_API gyrf_status gyrf_source_stats(const gyrf_source *s, uint64_t *gaps, uint64_t *lost,
                                                  uint64_t *checksum_errors, uint64_t *malformed) noexcept
{
    gyrf_source *h = const_cast<gyrf_source *>(s);
    return guard<kTagSource>(h, [&] {
        const core::DecoderStats d = h->src->decoder_stats();
        if (gaps)
            *gaps = h->src->gaps();
        if (lost)
            *lost = h->src->lost_samples();
        if (checksum_errors)
            *checksum_errors = d.checksum_errors;
        if (malformed)
            *malformed = d.malformed;
    });
}

extern "C" GYRF_API const char *gyrf_source_last_error(const gyrf_source *s) noexcept
{
    if (s == nullptr || s->tag != kTagSource)
        return "invalid handle";
    return s->message;
}

extern "C" GYRF_API void gyrf_source_close(gyrf_source *s) noexcept
{ gyrf::api::destroy_handle<kTagSource>(s); }

extern "C" GYRF_API gyrf_status gyrf_iio_list(const char *sysfs_root, gyrf_iio_info *out, size_t capacity, size_t *count) noexcept
{
    g_open_error[0] = '\0';
    try {
        if (count == nullptr)
            core::fail(core::ErrorKind::invalid_argument, "count must not be NULL");
        core::IioRoots roots;
        if (sysfs_root)
            roots.sysfs = sysfs_root;
        const std::vector<core::IioGyroInfo> found = core::iio_list_gyros(roots);
        *count = found.size();
        for (std::size_t i = 0; out && i < found.size() && i < capacity; ++i) {
            if (out[i].struct_size < sizeof(gyrf_iio_info))
                core::fail(core::ErrorKind::invalid_argument, "out[i].struct_size must be sizeof(gyrf_iio_info)");
            gyrf_iio_info &o = out[i];
            std::snprintf(o.id, sizeof o.id, "%s", found[i].id.c_str());
            if (found[i].name.size() < sizeof o.name)
                std::snprintf(o.name, sizeof o.name, "%s", found[i].name.c_str());
            else // cut, and marked as cut: such a name cannot open the device
                std::snprintf(o.name, sizeof o.name, "%.*s...", static_cast<int>(sizeof o.name - 4), found[i].name.c_str());
            o.axes = 0;
            for (const auto &a : found[i].axes)
                o.axes |= a == "x" ? 1u : a == "y" ? 2u : 4u;
            o.rate_hz = found[i].sampling_frequency_hz;
            std::snprintf(o.available, sizeof o.available, "%s", found[i].available_frequencies.c_str());
        }
        return GYRF_OK;
    } catch (...) {
        return gyrf::api::map_current_exception(g_open_error);
    }
}

extern "C" GYRF_API const char *gyrf_protocol_name(int index) noexcept
{
    return gyrf::api::row_name(core::find_protocol(index));
}

extern "C" GYRF_API const char *gyrf_protocol_description(int index) noexcept
{
    return gyrf::api::row_description(core::find_protocol(index));
}

extern "C" GYRF_API gyrf_status gyrf_bag_topics(const char *path, gyrf_bag_topic *out, size_t capacity, size_t *count,
                                                const char **format) noexcept
{
    g_open_error[0] = '\0';
    try {
        if (path == nullptr || count == nullptr)
            core::fail(core::ErrorKind::invalid_argument, "path and count must not be NULL");
#if GYRF_HAVE_BAGS
        const auto bag = core::bag::open_bag(path);
        const auto &topics = bag->topics();
        for (std::size_t i = 0; out && i < topics.size() && i < capacity; ++i)
            if (out[i].struct_size < sizeof(gyrf_bag_topic))
                core::fail(core::ErrorKind::invalid_argument, "out[i].struct_size must be sizeof(gyrf_bag_topic)");
        for (std::size_t i = 0; out && i < topics.size() && i < capacity; ++i) {
            const core::bag::TopicInfo &t = topics[i];
            gyrf_bag_topic &o = out[i];
            gyrf::api::copy_cut(o.name, sizeof o.name, t.name);
            gyrf::api::copy_cut(o.type, sizeof o.type, t.type);
            o.messages = t.messages;
            o.first_ns = t.first_ns;
            o.last_ns = t.last_ns;
            o.holds_imu = core::bag::holds_imu(t) ? 1 : 0;
            o.device_id = t.device_id;
        }
        *count = topics.size();
        if (format)
            *format = bag->format_name();
        return GYRF_OK;
#else
        (void)out, (void)capacity, (void)format;
        core::fail(core::ErrorKind::unsupported, "this libgyrf was built without bag readers");
#endif
    } catch (...) {
        return gyrf::api::map_current_exception(g_open_error);
    }
}

extern "C" GYRF_API gyrf_status gyrf_log_parameter(const char *path, const char *name, double *value, int *found) noexcept
{
    g_open_error[0] = '\0';
    try {
        if (path == nullptr || name == nullptr || value == nullptr || found == nullptr)
            core::fail(core::ErrorKind::invalid_argument, "path, name, value and found must not be NULL");
        *found = 0;
#if GYRF_HAVE_BAGS
        const auto bag = core::bag::open_bag(path);
        double v = 0.0;
        if (bag->parameter(name, v)) {
            *value = v;
            *found = 1;
        }
        return GYRF_OK;
#else
        core::fail(core::ErrorKind::unsupported, "this libgyrf was built without bag readers");
#endif
    } catch (...) {
        return gyrf::api::map_current_exception(g_open_error);
    }
}

extern "C" GYRF_API const char *gyrf_bag_format_name(int index) noexcept
{
    const core::bag::BagFormatInfo *f = core::bag::find_bag_format(index);
    return f ? f->name : nullptr;
}

extern "C" GYRF_API const char *gyrf_bag_format_description(int index) noexcept
{
    const core::bag::BagFormatInfo *f = core::bag::find_bag_format(index);
    return f ? f->description : nullptr;
}

extern "C" GYRF_API int gyrf_bag_format_built(int index) noexcept
{
    const core::bag::BagFormatInfo *f = core::bag::find_bag_format(index);
    return f ? (f->built ? 1 : 0) : -1;
}

extern "C" GYRF_API gyrf_status gyrf_bag_probe(const char *path, int *format) noexcept
{
    if (path == nullptr || format == nullptr)
        return GYRF_E_INVALID_ARG;
    return gyrf::api::guard_stateless([&] { *format = core::bag::probe_bag_path(path); });
}

extern "C" GYRF_API gyrf_status gyrf_source_stamp_quality(const gyrf_source *s, gyrf_stamp_quality *quality) noexcept
{
    gyrf_source *h = const_cast<gyrf_source *>(s);
    return guard<kTagSource>(h, [&] {
        if (!quality || quality->struct_size < sizeof(gyrf_stamp_quality))
            core::fail(core::ErrorKind::invalid_argument,
                       "quality must not be NULL, quality->struct_size = sizeof(gyrf_stamp_quality)");
        const core::StampGrid &g = h->src->stamp_grid();
        gyrf::api::to_quality(g, std::min(h->src->stamps_kept(), core::Source::kStampsKept), *quality);
    });
}

extern "C" GYRF_API gyrf_status gyrf_source_stamp_holes(const gyrf_source *s, gyrf_stamp_hole *out, size_t capacity,
                                                        size_t *count) noexcept
{
    gyrf_source *h = const_cast<gyrf_source *>(s);
    return guard<kTagSource>(h, [&] {
        if (!count)
            core::fail(core::ErrorKind::invalid_argument, "count must not be NULL");
        const core::StampGrid &g = h->src->stamp_grid();
        for (std::size_t i = 0; out && i < std::min(capacity, g.holes.size()); ++i)
            out[i] = gyrf_stamp_hole{g.holes[i].row, g.holes[i].periods, g.holes[i].lost};
        *count = g.holes.size();
    });
}
