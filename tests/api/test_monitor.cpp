// The health monitor (gyrf-monitor.h) measured by simulation, through the C
// API, from baselines that the library's own characterisation (gyrf_imu, the
// JSON file `gyrf imu` writes) made of a simulated 2 h record at 100 Hz
// (imu_noise_sim.hpp: white noise, flicker, random walk from IEEE 952 terms):
// - an unchanged gyro, 100 h (GYRF_TEST_SCALE=small: 25 h): false alarms per
//   term at or below the rate asked (1 per 100 h: 0-3 allowed), for a
//   B-dominated and a K-dominated sensor;
// - N raised 1.5x at hour 1: degraded within 10 min, the factor within 15 %
//   30 min on; B doubled: within 1 h; K doubled: "not yet decidable" until
//   the time the monitor gave at the start, then degraded within the time a
//   decision takes (decidable_in_s at the start: the doc's formula, exact);
// - a stuck output and a saturation episode: reported within 1 s of data;
//   a bias step, a stopped time line and lost samples: said as they happen.
#include <gyrf/gyrf.h>

#include "../unit/imu_noise_sim.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <cstdarg>
#include <cstddef>
#include <csetjmp>

extern "C" {
#include <cmocka.h>
}

using gyrf_test::ImuNoiseSim;

namespace {

constexpr double kRate = 100.0;
struct Sensor {
    double n, b, k;
};
// rad/s based: N rad/s/sqrt(Hz), B rad/s, K rad/s^2/sqrt(Hz).
constexpr Sensor kFlickerSensor{1e-3, 5e-4, 2e-5}; // B shows: N and B tested
constexpr Sensor kWalkSensor{1e-3, 1e-4, 2e-4};    // K shows: N and K tested

bool small_scale()
{
    const char *s = std::getenv("GYRF_TEST_SCALE");
    return s && std::strcmp(s, "small") == 0;
}

// gyrf imu's JSON for a 2 h record of the sensor (seed differs from the run's).
std::string baseline_json(const Sensor &s, std::uint64_t seed)
{
    ImuNoiseSim sim(kRate, s.n, s.b, s.k, seed);
    std::vector<double> x(static_cast<std::size_t>(7200 * kRate));
    for (double &v : x)
        v = sim.next();
    gyrf_imu *h = nullptr;
    assert_int_equal(gyrf_imu_create(&h), GYRF_OK);
    assert_int_equal(gyrf_imu_set_param(h, GYRF_IMU_PARAM_CLOSED_LOOP, 0.0), GYRF_OK);
    gyrf_imu_record r{};
    r.struct_size = sizeof r;
    r.rate_hz = kRate;
    assert_int_equal(gyrf_imu_set_record(h, &r), GYRF_OK);
    assert_int_equal(gyrf_imu_add_axis(h, "gyro_x", GYRF_IMU_RAD_S, x.data(), x.size()), GYRF_OK);
    size_t len = 0;
    assert_int_equal(gyrf_imu_write(h, "json", nullptr, 0, &len), GYRF_OK);
    std::string out(len + 1, '\0');
    assert_int_equal(gyrf_imu_write(h, "json", &out[0], out.size(), &len), GYRF_OK);
    out.resize(len);
    gyrf_imu_destroy(h);
    return out;
}

gyrf_monitor *monitor_for(const std::string &json)
{
    gyrf_monitor *m = nullptr;
    if (gyrf_monitor_create_json(&m, nullptr, json.c_str(), "gyroscope") != GYRF_OK)
        fail_msg("%s", gyrf_monitor_open_error());
    return m;
}

gyrf_monitor_axis_report report_of(const gyrf_monitor *m)
{
    gyrf_monitor_axis_report r{};
    r.struct_size = sizeof r;
    assert_int_equal(gyrf_monitor_report(m, 0, &r), GYRF_OK);
    return r;
}

// Pushes `seconds` of the simulation; calls on_event for each event.
template <class F>
void run(gyrf_monitor *m, ImuNoiseSim &sim, double from_s, double seconds, F &&on_event,
         double (*shape)(double t, double v) = nullptr)
{
    const auto first = static_cast<long long>(std::llround(from_s * kRate));
    const auto n = static_cast<long long>(std::llround(seconds * kRate));
    gyrf_monitor_event ev[64];
    for (long long i = first; i < first + n; ++i) {
        double v = sim.next();
        if (shape)
            v = shape(static_cast<double>(i) / kRate, v);
        assert_int_equal(gyrf_monitor_push(m, i * 10000000LL, &v), GYRF_OK);
        if (i % 100 == 99) {
            size_t count = 0;
            gyrf_monitor_take_events(m, ev, 64, &count, nullptr);
            for (size_t k = 0; k < count; ++k)
                on_event(ev[k]);
        }
    }
}

void unchanged(const Sensor &s, const char *what)
{
    const double hours = small_scale() ? 25.0 : 100.0;
    gyrf_monitor *m = monitor_for(baseline_json(s, 12));
    ImuNoiseSim sim(kRate, s.n, s.b, s.k, 12);
    int alarms[3] = {0, 0, 0}, faults = 0;
    run(m, sim, 0.0, hours * 3600.0, [&](const gyrf_monitor_event &e) {
        if (e.kind == GYRF_MONITOR_EVENT_VERDICT && e.verdict == GYRF_MONITOR_DEGRADED)
            ++alarms[e.term];
        if (e.kind == GYRF_MONITOR_EVENT_STUCK_START || e.kind == GYRF_MONITOR_EVENT_BIAS_STEP ||
            e.kind == GYRF_MONITOR_EVENT_SATURATION_START)
            ++faults;
    });
    const gyrf_monitor_axis_report r = report_of(m);
    std::printf("# %s, %.0f h unchanged: false alarms N %d, B %d, K %d, faults %d; tested: N tau %.3g s, B %.3g s, "
                "K %.3g s\n",
                what, hours, alarms[0], alarms[1], alarms[2], faults, r.tau_s[0], r.tau_s[1], r.tau_s[2]);
    for (int t = 0; t < 3; ++t)
        assert_true(alarms[t] <= 3);
    // Each sensor's showing term was tested (its baseline record resolved it).
    assert_true(r.tau_s[0] > 0.0 && (s.k > s.b ? r.tau_s[2] > 0.0 : r.tau_s[1] > 0.0));
    assert_true(faults <= 3); // the bias-step check runs at the same rate
    assert_int_equal(r.verdict[0], GYRF_MONITOR_CONSISTENT);
    gyrf_monitor_destroy(m);
}

void test_unchanged_flicker_sensor(void **) { unchanged(kFlickerSensor, "B-dominated sensor"); }
void test_unchanged_walk_sensor(void **) { unchanged(kWalkSensor, "K-dominated sensor"); }

// The time of the first "degraded" verdict of term after the change at 1 h.
double detect(const Sensor &s, int term, double factor, double hours, double *factor_after = nullptr,
              double factor_at_s = 0.0, double *decidable_at_start = nullptr, double *first_decided = nullptr)
{
    gyrf_monitor *m = monitor_for(baseline_json(s, 21));
    ImuNoiseSim sim(kRate, s.n, s.b, s.k, 22);
    if (decidable_at_start) {
        double v = sim.next();
        gyrf_monitor_push(m, 0, &v);
        *decidable_at_start = report_of(m).decidable_in_s[term];
    }
    double decided = -1.0, detected = -1.0;
    auto on = [&](const gyrf_monitor_event &e) {
        if (e.kind != GYRF_MONITOR_EVENT_VERDICT || e.term != term)
            return;
        if (decided < 0.0 && e.verdict != GYRF_MONITOR_UNDECIDED)
            decided = e.t_s;
        if (detected < 0.0 && e.verdict == GYRF_MONITOR_DEGRADED && e.t_s >= 3600.0)
            detected = e.t_s - 3600.0;
    };
    const double start = decidable_at_start ? 0.01 : 0.0;
    run(m, sim, start, 3600.0 - start, on);
    sim.set_terms(term == 0 ? s.n * factor : s.n, term == 1 ? s.b * factor : s.b, term == 2 ? s.k * factor : s.k);
    if (factor_after) {
        run(m, sim, 3600.0, factor_at_s, on);
        *factor_after = report_of(m).factor[term];
        run(m, sim, 3600.0 + factor_at_s, hours * 3600.0 - 3600.0 - factor_at_s, on);
    } else {
        run(m, sim, 3600.0, hours * 3600.0 - 3600.0, on);
    }
    if (first_decided)
        *first_decided = decided;
    gyrf_monitor_destroy(m);
    return detected;
}

void test_noise_density_raised(void **)
{
    double f = 0.0;
    const double t = detect(kFlickerSensor, GYRF_MONITOR_N, 1.5, 1.5, &f, 1800.0);
    std::printf("# N x1.5 at 1 h: degraded after %.1f s, factor %.3f 30 min on\n", t, f);
    assert_true(t >= 0.0 && t <= 600.0);
    assert_true(std::abs(f / 1.5 - 1.0) <= 0.15);
}

void test_bias_instability_doubled(void **)
{
    const double t = detect(kFlickerSensor, GYRF_MONITOR_B, 2.0, 2.5);
    std::printf("# B x2 at 1 h: degraded after %.0f s\n", t);
    assert_true(t >= 0.0 && t <= 3600.0);
}

void test_random_walk_doubled(void **)
{
    double decidable = 0.0, decided = 0.0;
    const double t = detect(kWalkSensor, GYRF_MONITOR_K, 2.0, 4.0, nullptr, 0.0, &decidable, &decided);
    std::printf("# K x2 at 1 h: decidable after %.0f s of data (the monitor's figure at the start), first verdict "
                "at %.0f s, degraded %.0f s after the change\n",
                decidable, decided, t);
    assert_true(std::isfinite(decidable) && decidable > 0.0);
    assert_true(decided >= 0.9 * decidable); // "not yet decidable" until then
    assert_true(t >= 0.0 && t <= decidable);
}

double stuck_from = 1800.0, stuck_to = 1805.0, stuck_value = 0.0;
double stuck_shape(double t, double v)
{
    if (t >= stuck_from && t < stuck_to)
        return stuck_value;
    return std::round(v / 1e-4) * 1e-4; // a 1e-4 rad/s quantisation
}
double saturation_shape(double t, double v)
{
    if (t >= 2000.0 && t < 2002.0)
        return 0.5; // the sensor's full scale, pinned
    return v;
}

void test_stuck_and_saturation(void **)
{
    std::string json = baseline_json(kFlickerSensor, 31);
    gyrf_monitor *m = monitor_for(json);
    ImuNoiseSim sim(kRate, kFlickerSensor.n, kFlickerSensor.b, kFlickerSensor.k, 32);
    double stuck_at = -1.0, stuck_end = -1.0;
    run(m, sim, 0.0, 1900.0, [&](const gyrf_monitor_event &e) {
        if (e.kind == GYRF_MONITOR_EVENT_STUCK_START && stuck_at < 0.0)
            stuck_at = e.t_s;
        if (e.kind == GYRF_MONITOR_EVENT_STUCK_END && stuck_end < 0.0)
            stuck_end = e.t_s;
    }, stuck_shape);
    std::printf("# stuck from %.0f s: reported at %.2f s (a run of %zu samples), ended at %.2f s\n", stuck_from,
                stuck_at, report_of(m).stuck_run, stuck_end);
    assert_true(stuck_at >= stuck_from && stuck_at <= stuck_from + 1.0);
    assert_true(stuck_end >= stuck_to && stuck_end <= stuck_to + 0.02);
    gyrf_monitor_destroy(m);

    gyrf_monitor_config c{};
    c.struct_size = sizeof c;
    gyrf_monitor_axis a{};
    a.struct_size = sizeof a;
    a.name = "gyro_x";
    a.noise_density = kFlickerSensor.n;
    a.bias_instability = kFlickerSensor.b;
    a.full_scale = 0.5;
    c.rate_hz = kRate;
    assert_int_equal(gyrf_monitor_create(&m, &c, &a, 1), GYRF_OK);
    ImuNoiseSim sim2(kRate, kFlickerSensor.n, kFlickerSensor.b, kFlickerSensor.k, 33);
    double sat_at = -1.0;
    unsigned faults_in_window = 0;
    run(m, sim2, 0.0, 2001.0, [&](const gyrf_monitor_event &e) {
        if (e.kind == GYRF_MONITOR_EVENT_SATURATION_START && sat_at < 0.0)
            sat_at = e.t_s;
    }, saturation_shape);
    faults_in_window = report_of(m).faults;
    int worst = 0;
    gyrf_monitor_worst(m, &worst, nullptr);
    std::printf("# saturation from 2000 s: reported at %.2f s\n", sat_at);
    assert_true(sat_at >= 2000.0 && sat_at <= 2001.0);
    assert_true(faults_in_window & GYRF_MONITOR_SATURATED);
    assert_int_equal(worst, 2);
    gyrf_monitor_destroy(m);
}

// A bias step of 0.05 rad/s (about 35 sd of a 1 s window mean), a time
// line that stops (a stamp repeated for 3 s) and resumes, and a gap of 50
// lost samples: each said once, as it happens.
void test_bias_step_time_line_and_gap(void **)
{
    gyrf_monitor *m = monitor_for(baseline_json(kFlickerSensor, 41));
    ImuNoiseSim sim(kRate, kFlickerSensor.n, kFlickerSensor.b, kFlickerSensor.k, 42);
    gyrf_monitor_event ev[64];
    double step_at = -1.0, stopped_at = -1.0, resumed_at = -1.0;
    int steps = 0;
    bool gap_window = false;
    for (long long i = 0; i < 3000LL * 100; ++i) {
        double v = sim.next() + (i >= 100000 ? 0.05 : 0.0);
        long long stamp = i;
        if (i >= 150000 && i < 150300)
            stamp = 150000; // the stamps stop for 3 s
        if (i >= 200000)
            stamp = i + 50; // 50 samples lost
        assert_int_equal(gyrf_monitor_push(m, stamp * 10000000LL, &v), GYRF_OK);
        size_t count = 0;
        gyrf_monitor_take_events(m, ev, 64, &count, nullptr);
        for (size_t k = 0; k < count; ++k) {
            if (ev[k].kind == GYRF_MONITOR_EVENT_BIAS_STEP) {
                ++steps;
                if (step_at < 0.0)
                    step_at = ev[k].t_s;
            }
            if (ev[k].kind == GYRF_MONITOR_EVENT_TIME_STOPPED && stopped_at < 0.0)
                stopped_at = ev[k].t_s;
            if (ev[k].kind == GYRF_MONITOR_EVENT_TIME_RESUMED && resumed_at < 0.0)
                resumed_at = ev[k].t_s;
        }
        if (i == 200099)
            gap_window = (report_of(m).faults & GYRF_MONITOR_GAP) != 0;
    }
    std::printf("# bias step at 1000 s: said at %.1f s (%d step events); stamps stopped at 1500 s: said at %.2f s, "
                "resumed at %.2f s; 50 samples lost at 2000 s: the window flagged %d\n",
                step_at, steps, stopped_at, resumed_at, gap_window ? 1 : 0);
    assert_true(step_at >= 1000.0 && step_at <= 1002.0 && steps <= 2);
    assert_true(stopped_at >= 1500.0 && stopped_at <= 1500.02);
    assert_true(resumed_at >= 1500.0 && resumed_at <= 1503.1);
    assert_true(gap_window);
    unsigned faults = 0;
    int worst = 0;
    gyrf_monitor_worst(m, &worst, &faults);
    assert_true((faults & GYRF_MONITOR_BIAS_STEP) && (faults & GYRF_MONITOR_TIME_STOPPED) && worst == 2);
    gyrf_monitor_destroy(m);
}

void test_errors(void **)
{
    gyrf_monitor *m = nullptr;
    assert_int_equal(gyrf_monitor_create_json(&m, nullptr, "{\"axes\": 3}", nullptr), GYRF_E_BAD_DATA);
    assert_non_null(std::strstr(gyrf_monitor_open_error(), "axes"));
    assert_null(m);
    gyrf_monitor_axis a{};
    a.struct_size = sizeof a;
    gyrf_monitor_config c{};
    c.struct_size = sizeof c;
    c.rate_hz = 100.0;
    assert_int_equal(gyrf_monitor_create(&m, &c, &a, 1), GYRF_E_INVALID_ARG); // N 0
    assert_non_null(std::strstr(gyrf_monitor_open_error(), "noise density"));
    a.noise_density = 1e-3;
    c.window_s = 0.01; // one sample
    assert_int_equal(gyrf_monitor_create(&m, &c, &a, 1), GYRF_E_INVALID_ARG);
    c.window_s = 0.0;
    assert_int_equal(gyrf_monitor_create(&m, &c, &a, 1), GYRF_OK);
    assert_int_equal(gyrf_monitor_push(m, 0, nullptr), GYRF_E_INVALID_ARG);
    gyrf_monitor_axis_report r{};
    r.struct_size = sizeof r;
    assert_int_equal(gyrf_monitor_report(m, 1, &r), GYRF_E_INVALID_ARG);
    assert_string_equal(gyrf_monitor_axis_name(m, 0), "axis_0");
    gyrf_monitor_destroy(m);
    gyrf_monitor_destroy(nullptr);
}

} // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_noise_density_raised),
        cmocka_unit_test(test_bias_instability_doubled),
        cmocka_unit_test(test_random_walk_doubled),
        cmocka_unit_test(test_stuck_and_saturation),
        cmocka_unit_test(test_bias_step_time_line_and_gap),
        cmocka_unit_test(test_unchanged_flicker_sensor),
        cmocka_unit_test(test_unchanged_walk_sensor),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
