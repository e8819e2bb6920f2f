// C shim of gyrf-imu.h: argument checks and copies between the public structs
// and core/imu; the characterisation and the writers live in core/imu.
#include "gyrf/gyrf-imu.h"

#include "api/guard.hpp"
#include "api/imu_handle.hpp"
#include "api/stamp_quality.hpp"
#include "imu/imu_characterisation.hpp"
#include "imu/param_formats.hpp"
#include "imu/sensor_axis.hpp"
#include "report/imu_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using gyrf::api::guard;
using gyrf::api::invalid;
using gyrf::api::raw_enum;
using gyrf::api::require_nonnull;
namespace core = gyrf::core;
namespace imu = gyrf::core::imu;
namespace report = gyrf::core::report;

namespace {
using gyrf::api::kTagImu;

static_assert(static_cast<int>(imu::AxisUnit::m_s2) == GYRF_IMU_M_S2 && static_cast<int>(imu::AxisUnit::deg_s) == GYRF_IMU_DEG_S,
              "AxisUnit must match gyrf_imu_unit");
static_assert(static_cast<int>(imu::Choice::mean) == GYRF_IMU_MEAN, "Choice must match gyrf_imu_choice");

gyrf_imu_estimate to_public(const imu::Estimate &e)
{
    return {e.value, e.sigma, e.upper, e.resolved ? 1 : 0};
}

// Text into a caller's buffer by the two-call idiom.
void copy_text(const std::string &text, char *out, size_t capacity, size_t *length)
{
    *length = text.size();
    if (out != nullptr && capacity > text.size())
        std::memcpy(out, text.c_str(), text.size() + 1);
}

void require_struct(const size_t *struct_size, size_t needed, const char *name)
{
    require_nonnull(struct_size, name);
    if (*struct_size < needed)
        invalid(std::string(name) + "->struct_size is " + std::to_string(*struct_size) + ", at least " +
                std::to_string(needed) + " expected (set it to sizeof)");
}

} // namespace

namespace {
const imu::AxisCharacterisation &axis_at(const gyrf_imu *h, size_t index)
{
    if (index >= h->c.axes())
        invalid("axis index " + std::to_string(index) + " out of range (" + std::to_string(h->c.axes()) + " axes)");
    return h->c.axis(index);
}
} // namespace

extern "C" GYRF_API gyrf_status gyrf_imu_create(gyrf_imu **out) noexcept
{
    if (out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = nullptr;
    return gyrf::api::guard_stateless([&] { *out = new gyrf_imu(); });
}

extern "C" GYRF_API void gyrf_imu_destroy(gyrf_imu *h) noexcept
{
    gyrf::api::destroy_handle<kTagImu>(h);
}

extern "C" GYRF_API gyrf_status gyrf_imu_set_param(gyrf_imu *h, gyrf_imu_param key, double value) noexcept
{
    return guard<kTagImu>(h, [&] {
        const std::string v = gyrf::api::number_text(value);
        switch (raw_enum(key)) {
        case GYRF_IMU_PARAM_CHOICE:
            if (value != 0.0 && value != 1.0)
                invalid("choice must be GYRF_IMU_WORST (0) or GYRF_IMU_MEAN (1), got " + v);
            h->c.choice = static_cast<imu::Choice>(static_cast<int>(value));
            return;
        case GYRF_IMU_PARAM_INFLATE:
            if (!std::isfinite(value) || !(value >= 1.0))
                invalid("inflate must be a finite factor >= 1, got " + v);
            h->c.inflate = value;
            return;
        case GYRF_IMU_PARAM_SEED:
            if (!(value >= 0.0 && value <= 9007199254740992.0) || value != std::floor(value))
                invalid("seed must be an integer in [0, 2^53], got " + v);
            h->c.seed = static_cast<std::uint64_t>(value);
            return;
        case GYRF_IMU_PARAM_CLOSED_LOOP:
            if (value != 0.0 && value != 1.0)
                invalid("closed_loop must be 0 or 1, got " + v);
            h->c.closed_loop = value == 1.0;
            return;
        case GYRF_IMU_PARAM_PX4_PREDICT_US:
            if (!(value >= 1000.0 && value <= 20000.0))
                invalid("px4_predict_us must be in [1000, 20000] us (EKF2_PREDICT_US's range), got " + v);
            h->c.px4_predict_us = value;
            return;
        case GYRF_IMU_PARAM_ARDUPILOT_LOOP_HZ:
            if (!(value >= 50.0 && value <= 2000.0))
                invalid("ardupilot_loop_hz must be in [50, 2000] Hz, got " + v);
            h->c.ardupilot_loop_hz = value;
            return;
        case GYRF_IMU_PARAM_FROM_LOG:
            if (!(value >= 0.0 && value <= 3.0) || value != std::floor(value))
                invalid("from_log must be 0..3 (bit 0 PX4, bit 1 ArduPilot), got " + v);
            h->c.px4_predict_from_log = (static_cast<int>(value) & 1) != 0;
            h->c.ardupilot_loop_from_log = (static_cast<int>(value) & 2) != 0;
            return;
        }
        invalid("unknown parameter key " + std::to_string(raw_enum(key)));
    });
}

extern "C" GYRF_API gyrf_status gyrf_imu_set_record(gyrf_imu *h, const gyrf_imu_record *record) noexcept
{
    return guard<kTagImu>(h, [&] {
        require_nonnull(record, "record");
        require_struct(&record->struct_size, sizeof(gyrf_imu_record), "record");
        if (h->c.axes() > 0)
            core::fail(core::ErrorKind::state, "the record is set before the first axis (the axes are analysed at its rate)");
        if (!std::isfinite(record->rate_hz) || !(record->rate_hz > 0.0))
            invalid("record rate_hz must be finite and > 0, got " + gyrf::api::number_text(record->rate_hz));
        if (!std::isfinite(record->sensor_rate_hz) || record->sensor_rate_hz < 0.0)
            invalid("record sensor_rate_hz must be finite and >= 0 (0: not given), got " +
                    gyrf::api::number_text(record->sensor_rate_hz));
        imu::RecordInfo r;
        r.file = record->file ? record->file : "";
        r.topic = record->topic ? record->topic : "";
        r.rate_hz = record->rate_hz;
        r.rate_from_stamps = record->rate_from_stamps != 0;
        r.sensor_rate_hz = record->sensor_rate_hz;
        if (record->stamps != nullptr) {
            const gyrf_stamp_quality &q = *record->stamps;
            require_struct(&q.struct_size, sizeof(gyrf_stamp_quality), "record->stamps");
            r.stamps = gyrf::api::figures_of(q);
        }
        r.stamps_back = record->stamps_back;
        r.stamps_repeated = record->stamps_repeated;
        h->c.record = std::move(r);
        h->record_set = true;
    });
}

extern "C" GYRF_API gyrf_status gyrf_imu_add_axis(gyrf_imu *h, const char *name, gyrf_imu_unit unit, const double *x,
                                                  size_t n) noexcept
{
    return guard<kTagImu>(h, [&] {
        require_nonnull(name, "name");
        require_nonnull(x, "x");
        const int u = raw_enum(unit);
        if (u < GYRF_IMU_DEG_S || u > GYRF_IMU_M_S2)
            invalid("unknown unit " + std::to_string(u) + " (GYRF_IMU_DEG_S, GYRF_IMU_RAD_S, GYRF_IMU_M_S2)");
        if (!h->record_set)
            core::fail(core::ErrorKind::state, "no record yet: call gyrf_imu_set_record first");
        h->c.add_axis(name, static_cast<imu::AxisUnit>(u), x, n);
    });
}

extern "C" GYRF_API gyrf_status gyrf_imu_axis_count(const gyrf_imu *h, size_t *count) noexcept
{
    return guard<kTagImu>(const_cast<gyrf_imu *>(h), [&] {
        require_nonnull(count, "count");
        *count = h->c.axes();
    });
}

extern "C" GYRF_API gyrf_status gyrf_imu_get_axis(const gyrf_imu *h, size_t index, gyrf_imu_axis *out) noexcept
{
    return guard<kTagImu>(const_cast<gyrf_imu *>(h), [&] {
        require_nonnull(out, "out");
        require_struct(&out->struct_size, sizeof(gyrf_imu_axis), "out");
        const imu::AxisCharacterisation &a = axis_at(h, index);
        gyrf_imu_axis r{};
        r.struct_size = out->struct_size;
        gyrf::api::copy_cut(r.name, sizeof r.name, a.name);
        r.unit = static_cast<gyrf_imu_unit>(a.unit);
        r.accelerometer = a.accel ? 1 : 0;
        r.to_si = a.to_si;
        r.noise_density = to_public(a.N);
        r.random_walk = to_public(a.K);
        r.b_coefficient = to_public(a.B_fit);
        r.bias_instability = a.bias_instability;
        r.bias_instability_low = a.bi_low;
        r.bias_instability_high = a.bi_high;
        r.bias_instability_tau = a.bi_tau;
        r.bias_instability_resolved = a.bi_resolved ? 1 : 0;
        r.fit_median_rel_error = a.median_rel_error;
        r.fit_worst_ratio = a.worst_ratio;
        r.fit_chi2_per_dof = a.chi2;
        r.fit_tau_min = a.fit_tau_min;
        r.fit_tau_max = a.fit_tau_max;
        r.loop_median_rel_error = a.loop_median;
        r.loop_worst_ratio = a.loop_worst;
        r.loop_inside_ci = a.loop_inside;
        r.loop_points = a.loop_points;
        r.hours_for_random_walk_20pct = a.hours_needed;
        r.hours_is_lower_bound = a.hours_lower_bound ? 1 : 0;
        *out = r;
    });
}

extern "C" GYRF_API gyrf_status gyrf_imu_axis_array(const gyrf_imu *h, size_t index, gyrf_imu_array key, double *out,
                                                    size_t capacity, size_t *count) noexcept
{
    return guard<kTagImu>(const_cast<gyrf_imu *>(h), [&] {
        require_nonnull(count, "count");
        const imu::AxisCharacterisation &a = axis_at(h, index);
        const std::vector<double> *v = nullptr;
        bool si = true;
        switch (raw_enum(key)) {
        case GYRF_IMU_TAU: v = &a.tau; si = false; break;
        case GYRF_IMU_DEV: v = &a.dev; break;
        case GYRF_IMU_CI_LOW: v = &a.lo; break;
        case GYRF_IMU_CI_HIGH: v = &a.hi; break;
        case GYRF_IMU_EDF: v = &a.edf; si = false; break;
        case GYRF_IMU_MODEL_DEV: v = &a.model; break;
        case GYRF_IMU_SIMULATED_DEV: v = &a.sim_dev; break;
        default: invalid("unknown array key " + std::to_string(raw_enum(key)));
        }
        *count = v->size();
        if (out != nullptr && capacity >= v->size())
            for (std::size_t i = 0; i < v->size(); ++i)
                out[i] = si ? (*v)[i] * a.to_si : (*v)[i];
    });
}

extern "C" GYRF_API gyrf_status gyrf_imu_chosen(const gyrf_imu *h, gyrf_imu_sensor sensor, gyrf_imu_term term,
                                                gyrf_imu_choice choice, gyrf_imu_value *out) noexcept
{
    return guard<kTagImu>(const_cast<gyrf_imu *>(h), [&] {
        require_nonnull(out, "out");
        require_struct(&out->struct_size, sizeof(gyrf_imu_value), "out");
        const int s = raw_enum(sensor), t = raw_enum(term), c = raw_enum(choice);
        if (s < 0 || s > 1 || t < 0 || t > 1 || c < 0 || c > 1)
            invalid("sensor, term and choice must be gyrf_imu_sensor, gyrf_imu_term and gyrf_imu_choice values");
        const imu::Chosen v = h->c.choose(s == GYRF_IMU_ACCELEROMETER, t == GYRF_IMU_RANDOM_WALK, static_cast<imu::Choice>(c));
        gyrf_imu_value r{};
        r.struct_size = out->struct_size;
        r.value = v.value;
        r.sigma = v.sigma;
        r.resolved = v.resolved ? 1 : 0;
        gyrf::api::copy_cut(r.from, sizeof r.from, v.from);
        *out = r;
    });
}

extern "C" GYRF_API gyrf_status gyrf_imu_warnings(const gyrf_imu *h, char *out, size_t capacity, size_t *length) noexcept
{
    return guard<kTagImu>(const_cast<gyrf_imu *>(h), [&] {
        require_nonnull(length, "length");
        std::string text;
        for (const std::string &w : h->c.warnings())
            text += (text.empty() ? "" : "\n") + w;
        copy_text(text, out, capacity, length);
    });
}

extern "C" GYRF_API int gyrf_imu_axis_index(const char *name, gyrf_imu_sensor sensor) noexcept
{
    if (!name || (sensor != GYRF_IMU_GYROSCOPE && sensor != GYRF_IMU_ACCELEROMETER))
        return -1;
    return imu::sensor_axis_of_name(name, sensor == GYRF_IMU_ACCELEROMETER);
}

extern "C" GYRF_API const char *gyrf_imu_format_name(int index) noexcept
{
    const imu::ParamFormat *f = imu::find_param_format(index);
    return f ? f->name : nullptr;
}

extern "C" GYRF_API const char *gyrf_imu_format_description(int index) noexcept
{
    const imu::ParamFormat *f = imu::find_param_format(index);
    return f ? f->description : nullptr;
}

extern "C" GYRF_API const char *gyrf_imu_format_file_name(int index) noexcept
{
    const imu::ParamFormat *f = imu::find_param_format(index);
    return f ? f->file_name : nullptr;
}

extern "C" GYRF_API gyrf_status gyrf_imu_write(const gyrf_imu *h, const char *format, char *out, size_t capacity,
                                               size_t *length) noexcept
{
    return guard<kTagImu>(const_cast<gyrf_imu *>(h), [&] {
        require_nonnull(format, "format");
        require_nonnull(length, "length");
        const imu::ParamFormat *f = imu::find_param_format(format);
        if (f == nullptr) {
            std::string names;
            for (int i = 0; imu::find_param_format(i); ++i)
                names += (i ? ", " : "") + std::string(imu::find_param_format(i)->name);
            invalid("unknown format \"" + std::string(format) + "\" (" + names + ")");
        }
        copy_text(f->write(h->c), out, capacity, length);
    });
}

extern "C" GYRF_API gyrf_status gyrf_imu_report(const gyrf_imu *h, const char *title, char *out, size_t capacity,
                                                size_t *length) noexcept
{
    return guard<kTagImu>(const_cast<gyrf_imu *>(h), [&] {
        require_nonnull(length, "length");
        copy_text(report::imu_report_html(h->c, title ? title : ""), out, capacity, length);
    });
}

extern "C" GYRF_API const char *gyrf_imu_last_error(const gyrf_imu *h) noexcept
{
    if (h == nullptr)
        return "gyrf_imu handle is NULL";
    if (h->tag != kTagImu)
        return "not a live gyrf_imu handle";
    return h->message;
}
