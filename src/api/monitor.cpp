// C shim of gyrf-monitor.h over core/monitor.
#include "gyrf/gyrf-monitor.h"

#include "api/guard.hpp"
#include "monitor/baseline.hpp"
#include "monitor/monitor.hpp"

#include <cmath>
#include <memory>
#include <string>

using gyrf::api::guard;
using gyrf::api::invalid;
using gyrf::api::require_nonnull;
namespace mon = gyrf::core::monitor;

namespace {
constexpr std::uint32_t kTagMonitor = 0x67796d6eu; // "gymn"
thread_local char g_open_error[gyrf::api::kMessageSize] = "";

static_assert(static_cast<int>(mon::Verdict::degraded) == GYRF_MONITOR_DEGRADED, "verdicts must match");
static_assert(mon::kFaultStuck == GYRF_MONITOR_STUCK && mon::kFaultSaturated == GYRF_MONITOR_SATURATED &&
                  mon::kFaultBiasStep == GYRF_MONITOR_BIAS_STEP && mon::kFaultTimeStopped == GYRF_MONITOR_TIME_STOPPED &&
                  mon::kMotion == GYRF_MONITOR_MOTION && mon::kGap == GYRF_MONITOR_GAP,
              "fault bits must match");
static_assert(static_cast<int>(mon::EventKind::motion_end) == GYRF_MONITOR_EVENT_MOTION_END, "event kinds must match");

// The public settings with their defaults filled in; 0 leaves a default.
mon::MonitorConfig config_of(const gyrf_monitor_config *c, double file_rate)
{
    mon::MonitorConfig out;
    out.rate_hz = file_rate;
    if (c == nullptr)
        return out;
    if (c->struct_size < sizeof(gyrf_monitor_config))
        invalid("config->struct_size must be sizeof(gyrf_monitor_config)");
    if (c->rate_hz != 0.0)
        out.rate_hz = c->rate_hz;
    if (c->false_alarms_per_hour != 0.0)
        out.false_alarms_per_hour = c->false_alarms_per_hour;
    if (c->window_s != 0.0)
        out.window_s = c->window_s;
    if (c->horizon_s != 0.0)
        out.horizon_s = c->horizon_s;
    if (c->random_walk_horizon_s != 0.0)
        out.random_walk_horizon_s = c->random_walk_horizon_s;
    else if (out.random_walk_horizon_s < out.horizon_s)
        out.random_walk_horizon_s = 6.0 * out.horizon_s;
    if (c->tolerance != 0.0)
        out.tolerance = c->tolerance;
    if (c->motion_factor != 0.0)
        out.motion_factor = c->motion_factor < 0.0 ? 0.0 : c->motion_factor;
    return out;
}
} // namespace

struct gyrf_monitor : gyrf::api::HandleBase {
    explicit gyrf_monitor(std::unique_ptr<mon::Monitor> m) : HandleBase(kTagMonitor), monitor(std::move(m)) {}
    std::unique_ptr<mon::Monitor> monitor;
};

namespace {
template <class F> gyrf_status create(gyrf_monitor **out, F &&make) noexcept
{
    g_open_error[0] = '\0';
    if (out == nullptr) {
        gyrf::api::set_message(g_open_error, "argument 'out' is NULL");
        return GYRF_E_INVALID_ARG;
    }
    *out = nullptr;
    try {
        *out = new gyrf_monitor(make());
        return GYRF_OK;
    } catch (...) {
        return gyrf::api::map_current_exception(g_open_error);
    }
}
} // namespace

extern "C" GYRF_API gyrf_status gyrf_monitor_create(gyrf_monitor **out, const gyrf_monitor_config *config,
                                                    const gyrf_monitor_axis *axes, size_t n) noexcept
{
    return create(out, [&] {
        require_nonnull(config, "config");
        require_nonnull(axes, "axes");
        std::vector<mon::AxisBaseline> base;
        for (std::size_t i = 0; i < n; ++i) {
            const gyrf_monitor_axis &a = axes[i];
            if (a.struct_size < sizeof(gyrf_monitor_axis))
                invalid("axes[" + std::to_string(i) + "].struct_size must be sizeof(gyrf_monitor_axis)");
            for (double v : {a.noise_density, a.bias_instability, a.random_walk, a.noise_density_rel,
                             a.bias_instability_rel, a.random_walk_rel, a.full_scale, a.resolution})
                if (!(v >= 0.0) || !std::isfinite(v))
                    invalid("axes[" + std::to_string(i) + "]: every term, error, full scale and resolution must be "
                                                          "finite and >= 0");
            mon::AxisBaseline b;
            b.name = a.name ? a.name : "axis_" + std::to_string(i);
            b.accelerometer = b.name.rfind("acc", 0) == 0; // "accel_x", "acc_x": an accelerometer axis
            b.noise_density = a.noise_density;
            b.bias_instability = a.bias_instability;
            b.random_walk = a.random_walk;
            b.noise_density_rel = a.noise_density_rel;
            b.bias_instability_rel = a.bias_instability_rel;
            b.random_walk_rel = a.random_walk_rel;
            b.full_scale = a.full_scale;
            b.resolution = a.resolution;
            base.push_back(std::move(b));
        }
        return std::make_unique<mon::Monitor>(config_of(config, 0.0), std::move(base));
    });
}

extern "C" GYRF_API gyrf_status gyrf_monitor_create_json(gyrf_monitor **out, const gyrf_monitor_config *config,
                                                         const char *json_text, const char *sensor) noexcept
{
    return create(out, [&] {
        require_nonnull(json_text, "json_text");
        double rate = 0.0;
        std::vector<mon::AxisBaseline> base = mon::baselines_from_json(json_text, sensor ? sensor : "", rate);
        return std::make_unique<mon::Monitor>(config_of(config, rate), std::move(base));
    });
}

extern "C" GYRF_API const char *gyrf_monitor_open_error(void) noexcept { return g_open_error; }

extern "C" GYRF_API gyrf_status gyrf_monitor_axes(const gyrf_monitor *m, size_t *axes) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor || axes == nullptr)
        return GYRF_E_INVALID_ARG;
    *axes = m->monitor->axes();
    return GYRF_OK;
}

extern "C" GYRF_API const char *gyrf_monitor_axis_name(const gyrf_monitor *m, size_t axis) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor || axis >= m->monitor->axes())
        return nullptr;
    return m->monitor->baseline(axis).name.c_str();
}

extern "C" GYRF_API gyrf_status gyrf_monitor_push(gyrf_monitor *m, int64_t t_ns, const double *values) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor || values == nullptr)
        return GYRF_E_INVALID_ARG;
    m->monitor->push(t_ns, values); // allocates nothing and does not throw
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_monitor_push_block(gyrf_monitor *m, const int64_t *t_ns, const double *values,
                                                        size_t n) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor || (n > 0 && (t_ns == nullptr || values == nullptr)))
        return GYRF_E_INVALID_ARG;
    const std::size_t axes = m->monitor->axes();
    for (std::size_t i = 0; i < n; ++i)
        m->monitor->push(t_ns[i], values + i * axes);
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_monitor_set_moving(gyrf_monitor *m, int moving) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor)
        return GYRF_E_INVALID_ARG;
    m->monitor->set_moving(moving != 0);
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_monitor_windows(const gyrf_monitor *m, uint64_t *windows, double *end_s) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor)
        return GYRF_E_INVALID_ARG;
    if (windows)
        *windows = m->monitor->windows();
    if (end_s)
        *end_s = m->monitor->window_end_s();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_monitor_report(const gyrf_monitor *m, size_t axis,
                                                    gyrf_monitor_axis_report *out) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor || out == nullptr || axis >= m->monitor->axes() ||
        out->struct_size < sizeof(gyrf_monitor_axis_report))
        return GYRF_E_INVALID_ARG;
    const mon::AxisReport &r = m->monitor->report(axis);
    const std::size_t size = out->struct_size;
    *out = gyrf_monitor_axis_report{};
    out->struct_size = size;
    for (int t = 0; t < 3; ++t) {
        const mon::TermResult &x = r.terms[t];
        out->verdict[t] = static_cast<int>(x.verdict);
        out->estimate[t] = r.estimate[t];
        out->low[t] = r.low[t];
        out->high[t] = r.high[t];
        out->factor[t] = x.factor;
        out->factor_low[t] = x.factor_low;
        out->factor_high[t] = x.factor_high;
        out->decidable_in_s[t] = r.tau[t] > 0.0 ? x.decidable_in_s : INFINITY;
        out->tau_s[t] = r.tau[t];
        out->observations[t] = x.observations;
    }
    out->faults = r.faults;
    out->stuck_run = r.stuck_run;
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_monitor_take_events(gyrf_monitor *m, gyrf_monitor_event *out, size_t capacity,
                                                         size_t *count, uint64_t *dropped) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor || count == nullptr || (capacity > 0 && out == nullptr))
        return GYRF_E_INVALID_ARG;
    std::size_t n = 0;
    mon::Event e;
    while (n < capacity && m->monitor->take_events(&e, 1) == 1) {
        out[n++] = gyrf_monitor_event{e.t_s, e.axis, static_cast<int>(e.kind), e.term, static_cast<int>(e.verdict), e.factor};
    }
    *count = n;
    if (dropped)
        *dropped = m->monitor->dropped_events();
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_monitor_worst(const gyrf_monitor *m, int *worst, unsigned *faults) noexcept
{
    if (m == nullptr || m->tag != kTagMonitor || worst == nullptr)
        return GYRF_E_INVALID_ARG;
    *worst = m->monitor->worst();
    if (faults)
        *faults = m->monitor->faults_seen();
    return GYRF_OK;
}

extern "C" GYRF_API const char *gyrf_monitor_last_error(const gyrf_monitor *m) noexcept
{
    return m == nullptr || m->tag != kTagMonitor ? "" : m->message;
}

extern "C" GYRF_API void gyrf_monitor_destroy(gyrf_monitor *m) noexcept
{
    gyrf::api::destroy_handle<kTagMonitor>(m);
}
