// C shim of gyrf-lot.h: copies between the public rows and core/lot, which
// holds the limits, the verdicts and the statistics.
#include "gyrf/gyrf-lot.h"

#include "api/guard.hpp"
#include "api/imu_handle.hpp"
#include "imu/imu_characterisation.hpp"
#include "lot/lot.hpp"
#include "lot/lot_units.hpp"
#include "report/lot_report.hpp"

#include <cmath>
#include <cstring>
#include <string>

using gyrf::api::guard;
using gyrf::api::invalid;
using gyrf::api::raw_enum;
using gyrf::api::require_nonnull;
namespace core = gyrf::core;
namespace lot = gyrf::core::lot;
namespace report = gyrf::core::report;

namespace {
constexpr std::uint32_t kTagLot = 0x67796c74u; // "gylt"
static_assert(static_cast<int>(lot::Verdict::error) == GYRF_LOT_ERROR, "Verdict must match gyrf_lot_verdict");

lot::TermValue from_public(const gyrf_lot_term &t)
{
    return {t.value, t.low, t.high, t.resolved != 0};
}

// An IMU axis's term as a lot judges it: the 68 % interval, or [0, upper].
lot::TermValue from_estimate(const core::imu::Estimate &e)
{
    if (e.resolved)
        return {e.value, std::max(0.0, e.value - e.sigma), e.value + e.sigma, true};
    return {e.value, 0.0, e.upper, false};
}
} // namespace

struct gyrf_lot : gyrf::api::HandleBase {
    gyrf_lot() : HandleBase(kTagLot) {}
    lot::Limits limits;
    std::vector<lot::Row> rows;
    lot::Summary summary;
    lot::AxisMap axis_map;
    std::vector<lot::Curve> curves;
    bool judged = false;
};

extern "C" GYRF_API gyrf_status gyrf_lot_create(gyrf_lot **out) noexcept
{
    if (out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = nullptr;
    return gyrf::api::guard_stateless([&] { *out = new gyrf_lot(); });
}

extern "C" GYRF_API void gyrf_lot_destroy(gyrf_lot *l) noexcept
{
    gyrf::api::destroy_handle<kTagLot>(l);
}

extern "C" GYRF_API gyrf_status gyrf_lot_read_limits(gyrf_lot *l, const char *path) noexcept
{
    return guard<kTagLot>(l, [&] {
        require_nonnull(path, "path");
        l->limits = lot::read_limits(path);
        l->judged = false;
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_read_limits_text(gyrf_lot *l, const char *yaml_text, const char *name) noexcept
{
    return guard<kTagLot>(l, [&] {
        require_nonnull(yaml_text, "yaml_text");
        l->limits = lot::read_limits_text(yaml_text, name && *name ? name : "limits");
        l->judged = false;
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_limit(const gyrf_lot *l, gyrf_imu_sensor sensor, const char *term, double *min,
                                               double *max) noexcept
{
    return guard<kTagLot>(const_cast<gyrf_lot *>(l), [&] {
        require_nonnull(term, "term");
        require_nonnull(min, "min");
        require_nonnull(max, "max");
        const int s = raw_enum(sensor);
        if (s < 0 || s > 1)
            invalid("sensor must be GYRF_IMU_GYROSCOPE or GYRF_IMU_ACCELEROMETER");
        lot::TermLimit tl;
        const auto sl = l->limits.terms.find(lot::sensor_name(s == GYRF_IMU_ACCELEROMETER));
        if (sl != l->limits.terms.end()) {
            const auto t = sl->second.find(term);
            if (t != sl->second.end())
                tl = t->second;
        }
        *min = tl.min;
        *max = tl.max;
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_add_row(gyrf_lot *l, const gyrf_lot_row *row) noexcept
{
    return guard<kTagLot>(l, [&] {
        require_nonnull(row, "row");
        if (row->struct_size < sizeof(gyrf_lot_row))
            invalid("row->struct_size too small (set it to sizeof)");
        require_nonnull(row->unit, "row->unit");
        lot::Row r;
        r.unit = row->unit;
        r.axis = row->axis ? row->axis : "";
        r.accelerometer = raw_enum(row->sensor) == GYRF_IMU_ACCELEROMETER;
        r.ok = row->ok != 0;
        r.reason = row->reason ? row->reason : "";
        r.hours = row->hours;
        r.terms[0] = from_public(row->noise_density);
        r.terms[1] = from_public(row->bias_instability);
        r.terms[2] = from_public(row->random_walk);
        l->rows.push_back(std::move(r));
        l->judged = false;
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_add_imu(gyrf_lot *l, const char *unit, const gyrf_imu *imu) noexcept
{
    return guard<kTagLot>(l, [&] {
        require_nonnull(unit, "unit");
        if (imu == nullptr || imu->tag != gyrf::api::kTagImu)
            invalid("imu is not a live gyrf_imu handle");
        const core::imu::ImuCharacterisation &c = imu->c;
        for (std::size_t i = 0; i < c.axes(); ++i) {
            const core::imu::AxisCharacterisation &a = c.axis(i);
            lot::Row r;
            r.unit = unit;
            r.axis = a.name;
            r.accelerometer = a.accel;
            r.hours = c.hours();
            r.terms[0] = from_estimate(a.N);
            r.terms[1] = {a.bias_instability, a.bi_low, a.bi_high, a.bi_resolved};
            r.terms[2] = from_estimate(a.K);
            l->rows.push_back(std::move(r));
            lot::Curve curve{unit, a.name, a.accel, a.tau, a.dev, a.lo, a.hi, a.model};
            for (std::vector<double> *v : {&curve.dev, &curve.lo, &curve.hi, &curve.model})
                for (double &d : *v)
                    d *= a.to_si;
            l->curves.push_back(std::move(curve));
        }
        l->judged = false;
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_add_curve(gyrf_lot *l, const char *unit, const char *axis,
                                                   gyrf_imu_sensor sensor, const double *tau, const double *dev,
                                                   size_t n) noexcept
{
    return guard<kTagLot>(l, [&] {
        require_nonnull(unit, "unit");
        require_nonnull(axis, "axis");
        if (sensor != GYRF_IMU_GYROSCOPE && sensor != GYRF_IMU_ACCELEROMETER)
            invalid("sensor must be GYRF_IMU_GYROSCOPE or GYRF_IMU_ACCELEROMETER");
        if (n > 0 && (tau == nullptr || dev == nullptr))
            invalid("tau and dev must not be NULL when n > 0");
        lot::Curve c{unit, axis, sensor == GYRF_IMU_ACCELEROMETER, {}, {}, {}, {}, {}};
        for (size_t i = 0; i < n; ++i)
            if (!(tau[i] > 0.0) || !std::isfinite(tau[i]))
                invalid("tau[" + std::to_string(i) + "] must be a finite time > 0");
        c.tau.assign(tau, tau + n);
        c.dev.assign(dev, dev + n); // NaN where a unit has no value at that tau
        l->curves.push_back(std::move(c));
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_report(const gyrf_lot *l, const char *title, char *out, size_t capacity,
                                                size_t *length) noexcept
{
    return guard<kTagLot>(const_cast<gyrf_lot *>(l), [&] {
        require_nonnull(length, "length");
        if (!l->judged)
            core::fail(core::ErrorKind::state, "not judged since the last change: call gyrf_lot_judge");
        const std::string text =
            report::lot_report_html(l->rows, l->summary, l->limits, l->curves, l->axis_map, title ? title : "");
        *length = text.size();
        if (out != nullptr && capacity > text.size())
            std::memcpy(out, text.c_str(), text.size() + 1);
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_map_axis(gyrf_lot *l, const char *name, const char *axis) noexcept
{
    return guard<kTagLot>(l, [&] {
        require_nonnull(name, "name");
        require_nonnull(axis, "axis");
        const std::string a = axis;
        if (a != "x" && a != "y" && a != "z" && !a.empty())
            invalid("axis \"" + a + "\" for channel \"" + name + "\": give x, y, z or \"\" (a group of its own)");
        l->axis_map[name] = a;
        l->judged = false;
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_judge(gyrf_lot *l, double k) noexcept
{
    return guard<kTagLot>(l, [&] {
        if (!std::isfinite(k))
            invalid("k must be finite (<= 0: the limits' k_sigma, else 4)");
        l->summary = lot::judge(l->rows, l->limits, k, l->axis_map);
        l->judged = true;
    });
}

namespace {
const lot::Row &judged_row(const gyrf_lot *l, size_t index)
{
    if (index >= l->rows.size())
        invalid("row index " + std::to_string(index) + " out of range (" + std::to_string(l->rows.size()) + " rows)");
    if (!l->judged)
        core::fail(core::ErrorKind::state, "not judged since the last change: call gyrf_lot_judge");
    return l->rows[index];
}
} // namespace

extern "C" GYRF_API gyrf_status gyrf_lot_get_verdict(const gyrf_lot *l, size_t index, gyrf_lot_verdict *verdict,
                                                     int *outlier) noexcept
{
    return guard<kTagLot>(const_cast<gyrf_lot *>(l), [&] {
        require_nonnull(verdict, "verdict");
        require_nonnull(outlier, "outlier");
        const lot::Row &r = judged_row(l, index);
        *verdict = static_cast<gyrf_lot_verdict>(r.verdict);
        *outlier = r.outlier ? 1 : 0;
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_text(const gyrf_lot *l, size_t index, gyrf_lot_text_key key, char *out,
                                              size_t capacity, size_t *length) noexcept
{
    return guard<kTagLot>(const_cast<gyrf_lot *>(l), [&] {
        require_nonnull(length, "length");
        std::string text;
        switch (raw_enum(key)) {
        case GYRF_LOT_VERDICT_REASON: text = judged_row(l, index).verdict_reason; break;
        case GYRF_LOT_OUTLIER_TERMS: text = judged_row(l, index).outlier_terms; break;
        case GYRF_LOT_SUMMARY_JSON:
            if (!l->judged)
                core::fail(core::ErrorKind::state, "not judged since the last change: call gyrf_lot_judge");
            text = lot::summary_json(l->summary);
            break;
        default: invalid("unknown text key " + std::to_string(raw_enum(key)));
        }
        *length = text.size();
        if (out != nullptr && capacity > text.size())
            std::memcpy(out, text.c_str(), text.size() + 1);
    });
}

extern "C" GYRF_API const char *gyrf_lot_verdict_name(gyrf_lot_verdict verdict) noexcept
{
    const int v = raw_enum(verdict);
    return v >= 0 && v <= GYRF_LOT_ERROR ? lot::verdict_name(static_cast<lot::Verdict>(v)) : nullptr;
}

extern "C" GYRF_API const char *gyrf_lot_last_error(const gyrf_lot *l) noexcept
{
    if (l == nullptr)
        return "gyrf_lot handle is NULL";
    if (l->tag != kTagLot)
        return "not a live gyrf_lot handle";
    return l->message;
}

// ---- gyrf_lot_units ------------------------------------------------------

namespace {
constexpr std::uint32_t kTagLotUnits = 0x67796c75u; // "gylu"
}

struct gyrf_lot_units : gyrf::api::HandleBase {
    gyrf_lot_units() : HandleBase(kTagLotUnits) {}
    lot::UnitFinder finder;
    std::string notes;
};

extern "C" GYRF_API gyrf_status gyrf_lot_units_create(gyrf_lot_units **out) noexcept
{
    if (out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = nullptr;
    return gyrf::api::guard_stateless([&] { *out = new gyrf_lot_units(); });
}

extern "C" GYRF_API void gyrf_lot_units_destroy(gyrf_lot_units *u) noexcept
{
    gyrf::api::destroy_handle<kTagLotUnits>(u);
}

extern "C" GYRF_API gyrf_status gyrf_lot_units_exclude(gyrf_lot_units *u, const char *path) noexcept
{
    return guard<kTagLotUnits>(u, [&] {
        require_nonnull(path, "path");
        u->finder.exclude(path);
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_units_add(gyrf_lot_units *u, const char *input, int as_recording) noexcept
{
    return guard<kTagLotUnits>(u, [&] {
        require_nonnull(input, "input");
        u->finder.add(input, as_recording != 0);
        std::string text;
        for (const std::string &n : u->finder.notes())
            text += (text.empty() ? "" : "\n") + n;
        u->notes = std::move(text);
    });
}

extern "C" GYRF_API gyrf_status gyrf_lot_units_count(const gyrf_lot_units *u, size_t *count) noexcept
{
    if (u == nullptr || u->tag != kTagLotUnits || count == nullptr)
        return GYRF_E_INVALID_ARG;
    *count = u->finder.units().size();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_lot_units_get(const gyrf_lot_units *u, size_t i, const char **path,
                                                   const char **name) noexcept
{
    if (u == nullptr || u->tag != kTagLotUnits || i >= u->finder.units().size())
        return GYRF_E_INVALID_ARG;
    if (path)
        *path = u->finder.units()[i].path.c_str();
    if (name)
        *name = u->finder.units()[i].name.c_str();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_lot_units_notes(const gyrf_lot_units *u, const char **text) noexcept
{
    if (u == nullptr || u->tag != kTagLotUnits || text == nullptr)
        return GYRF_E_INVALID_ARG;
    *text = u->notes.c_str();
    return GYRF_OK;
}

extern "C" GYRF_API const char *gyrf_lot_units_last_error(const gyrf_lot_units *u) noexcept
{
    return u != nullptr && u->tag == kTagLotUnits ? u->message : "invalid gyrf_lot_units handle";
}
