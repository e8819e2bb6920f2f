// gyrf imu: from a static recording to the noise parameters of an estimator
// (Kalibr, OpenVINS, VINS, MATLAB imuSensor, JSON), each with its interval,
// a verdict on the record's length, warnings from the time stamps, and a
// closed-loop check of the fitted terms. Conventions: docs/imu-params.md.
#include "stamp_json.hpp"
#include "commands.hpp"

#include "axis_analysis.hpp"
#include "bag_input.hpp"
#include "common.hpp"
#include "file_set.hpp"
#include "handles.hpp"
#include "input.hpp"
#include "plot.hpp"
#include "progress.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace gyrf_tool {

namespace {

constexpr double kG = 9.80665; // standard gravity, m/s^2 (CGPM 1901)

struct ImuOptions {
    InputOptions in;
    std::string format = "all";
    std::string choose = "worst";
    std::string out = ".";
    std::string plot;
    double inflate = 1.0;
    std::uint64_t seed = 1;
    bool json = false, quiet = false;
};

// What goes into a single-valued field: the worst (largest) axis or the mean,
// with its sigma (the mean's: the root of the summed variances over n).
struct Chosen {
    double value = NAN, sigma = NAN;
    std::string from; // axis name, or "mean of x, y, z"
    bool resolved = true;
};

Chosen choose(const std::vector<const AxisResult *> &axes, Estimate AxisResult::*field, const std::string &how)
{
    Chosen c;
    if (axes.empty())
        return c;
    auto value_of = [&](const AxisResult *a) {
        const Estimate &e = a->*field;
        return e.resolved ? e.value : std::isfinite(e.upper) ? e.upper : e.value;
    };
    if (how == "worst") {
        const AxisResult *w = axes.front();
        for (const AxisResult *a : axes)
            if (value_of(a) > value_of(w))
                w = a;
        c.value = value_of(w);
        c.sigma = (w->*field).resolved ? (w->*field).sigma : NAN;
        c.from = w->name;
        c.resolved = (w->*field).resolved;
        return c;
    }
    double sum = 0.0, var = 0.0;
    c.from = "mean of";
    for (const AxisResult *a : axes) {
        sum += value_of(a);
        var += (a->*field).sigma * (a->*field).sigma;
        c.from += " " + a->name;
        c.resolved = c.resolved && (a->*field).resolved;
    }
    const double n = static_cast<double>(axes.size());
    c.value = sum / n;
    c.sigma = c.resolved ? std::sqrt(var) / n : NAN;
    return c;
}

struct Summary {
    std::vector<AxisResult> gyro, accel;
    Chosen gN, gK, aN, aK;
    double rate = 0.0, hours = 0.0;
    nlohmann::json stamps; // stamp_json of the recording
    std::size_t samples = 0;
    std::string topic, file, choose;
    double inflate = 1.0;
    std::vector<std::string> warnings;
};

std::vector<const AxisResult *> pointers(const std::vector<AxisResult> &v)
{
    std::vector<const AxisResult *> p;
    for (const AxisResult &a : v)
        p.push_back(&a);
    return p;
}

std::string sci(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%.6e", v);
    return b;
}

std::string interval_comment(const Chosen &c, double inflate)
{
    if (!c.resolved)
        return "upper bound (the record does not resolve it)";
    if (!std::isfinite(c.sigma))
        return "";
    return "68 % [" + sci(std::max(0.0, c.value - c.sigma) * inflate) + ", " + sci((c.value + c.sigma) * inflate) + "]";
}

std::string provenance(const Summary &s)
{
    std::string text = "# Written by gyrf imu " + std::string(gyrf_version_string()) + " from " + s.file + " (" +
                       std::to_string(s.samples) + " samples at " + fmt(s.rate, "%.6g") + " Hz, " + fmt(s.hours, "%.2f") +
                       " h)\n";
    text += "# Single-valued fields take the " + s.choose + (s.choose == "worst" ? " axis" : " of the axes") +
            " (--choose); conventions: docs/imu-params.md of libgyrf.\n";
    if (s.inflate != 1.0)
        text += "# INFLATED: every noise value below is the measured one x " + fmt(s.inflate, "%g") +
                " (--inflate), on purpose.\n";
    for (const std::string &w : s.warnings)
        text += "# WARNING: " + w + "\n";
    return text;
}

bool has_accel(const Summary &s) { return !s.accel.empty(); }

std::string kalibr_body(const Summary &s, const std::string &indent)
{
    std::string t;
    const double x = s.inflate;
    auto field = [&](const char *key, const Chosen &c, const char *unit, const char *what) {
        t += indent + key + ": " + sci(c.value * x) + "  # " + unit + ", " + what + "; " + c.from + "; " +
             interval_comment(c, x) + "\n";
    };
    if (has_accel(s)) {
        field("accelerometer_noise_density", s.aN, "m/s^2/sqrt(Hz)", "white noise (continuous-time)");
        field("accelerometer_random_walk", s.aK, "m/s^3/sqrt(Hz)", "bias random walk (continuous-time)");
    } else {
        t += indent + "# no accelerometer in the input: accelerometer_noise_density and accelerometer_random_walk "
                      "are not written\n";
    }
    field("gyroscope_noise_density", s.gN, "rad/s/sqrt(Hz)", "white noise (continuous-time)");
    field("gyroscope_random_walk", s.gK, "rad/s^2/sqrt(Hz)", "bias random walk (continuous-time)");
    return t;
}

std::string rostopic_line(const Summary &s, const std::string &indent)
{
    if (s.topic.empty())
        return indent + "rostopic: /imu0  # not read from a bag: set your IMU topic\n";
    return indent + "rostopic: " + s.topic + "\n";
}

std::string kalibr_yaml(const Summary &s)
{
    std::string t = provenance(s);
    t += kalibr_body(s, "");
    t += rostopic_line(s, "");
    t += "update_rate: " + fmt(s.rate, "%.6g") + "  # Hz, the rate the densities are discretised with\n";
    return t;
}

std::string openvins_yaml(const Summary &s)
{
    // OpenVINS reads its kalibr_imu_chain.yaml with OpenCV's FileStorage,
    // which wants the "%YAML:1.0" first line.
    std::string t = "%YAML:1.0\n" + provenance(s) + "\nimu0:\n";
    t += "  T_i_b:\n    - [1.0, 0.0, 0.0, 0.0]\n    - [0.0, 1.0, 0.0, 0.0]\n    - [0.0, 0.0, 1.0, 0.0]\n"
         "    - [0.0, 0.0, 0.0, 1.0]\n";
    t += kalibr_body(s, "  ");
    t += rostopic_line(s, "  ");
    t += "  time_offset: 0.0\n";
    t += "  update_rate: " + fmt(s.rate, "%.6g") + "\n";
    t += "  model: \"kalibr\"\n";
    return t;
}

std::string vins_yaml(const Summary &s)
{
    // VINS-Mono/Fusion propagate their preintegration covariance with the
    // noise as per-sample standard deviations: the measurement noise enters
    // as n_d with n_d = density sqrt(rate), the bias as a white derivative of
    // sd w_d over each step dt (bias variance w_d^2 dt^2 per step), so
    // w_d = K sqrt(rate) for a continuous random walk K^2 dt per step.
    const double r = std::sqrt(s.rate), x = s.inflate;
    std::string t = "%YAML:1.0\n" + provenance(s);
    t += "# Discrete (per-sample) values at " + fmt(s.rate, "%.6g") +
         " Hz, as the VINS preintegration uses them: *_n = density x sqrt(rate), *_w = random walk x sqrt(rate).\n";
    auto field = [&](const char *key, const Chosen &c, const char *unit) {
        t += std::string(key) + ": " + sci(c.value * r * x) + "  # " + unit + "; " + c.from + "; " +
             (c.resolved && std::isfinite(c.sigma)
                  ? "68 % [" + sci(std::max(0.0, c.value - c.sigma) * r * x) + ", " + sci((c.value + c.sigma) * r * x) + "]"
                  : std::string("upper bound (not resolved)")) +
             "\n";
    };
    if (has_accel(s)) {
        field("acc_n", s.aN, "m/s^2");
        field("acc_w", s.aK, "m/s^3");
    } else {
        t += "# no accelerometer in the input: acc_n and acc_w are not written\n";
    }
    field("gyr_n", s.gN, "rad/s");
    field("gyr_w", s.gK, "rad/s^2");
    if (has_accel(s))
        t += "g_norm: 9.80665  # standard gravity; set your local value\n";
    return t;
}

std::string matlab_script(const Summary &s)
{
    // imuSensor's gyroparams/accelparams take per-axis vectors: NoiseDensity
    // (rad/s/sqrt(Hz), m/s^2/sqrt(Hz)), BiasInstability (rad/s, m/s^2: the
    // floor / 0.664), RandomWalk (rad/s*sqrt(Hz), m/s^2*sqrt(Hz): K).
    std::string t;
    std::string p = provenance(s);
    for (std::size_t i = 0; i < p.size(); ++i)
        t += p[i] == '#' && (i == 0 || p[i - 1] == '\n') ? '%' : p[i];
    auto vec = [&](const std::vector<AxisResult> &axes, auto get) {
        std::string v = "[";
        for (std::size_t i = 0; i < axes.size(); ++i)
            v += (i ? " " : "") + sci(get(axes[i]));
        return v + "]";
    };
    const double x = s.inflate;
    auto N = [&](const AxisResult &a) { return (a.N.resolved ? a.N.value : std::isfinite(a.N.upper) ? a.N.upper : a.N.value) * x; };
    auto K = [&](const AxisResult &a) { return (a.K.resolved ? a.K.value : std::isfinite(a.K.upper) ? a.K.upper : a.K.value) * x; };
    auto B = [&](const AxisResult &a) { return (std::isfinite(a.bias_instability) ? a.bias_instability : 0.0) * x; };
    t += "gyro = gyroparams('NoiseDensity', " + vec(s.gyro, N) + ", ...  % rad/s/sqrt(Hz)\n"
         "    'BiasInstability', " + vec(s.gyro, B) + ", ...  % rad/s (Allan floor / 0.664)\n"
         "    'RandomWalk', " + vec(s.gyro, K) + ");  % rad/s*sqrt(Hz)\n";
    if (has_accel(s)) {
        t += "accel = accelparams('NoiseDensity', " + vec(s.accel, N) + ", ...  % m/s^2/sqrt(Hz)\n"
             "    'BiasInstability', " + vec(s.accel, B) + ", ...  % m/s^2\n"
             "    'RandomWalk', " + vec(s.accel, K) + ");  % m/s^2*sqrt(Hz)\n";
        t += "imu = imuSensor('accel-gyro', 'SampleRate', " + fmt(s.rate, "%.6g") +
             ", 'Gyroscope', gyro, 'Accelerometer', accel);\n";
    } else {
        t += "imu = imuSensor('accel-gyro', 'SampleRate', " + fmt(s.rate, "%.6g") + ", 'Gyroscope', gyro);\n";
    }
    return t;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json estimate_json(const Estimate &e, double display, const std::string &unit, const std::string &display_unit)
{
    return {{"value", num(e.value)},
            {"sigma", num(e.resolved ? e.sigma : NAN)},
            {"ci68", e.resolved ? nlohmann::json{num(std::max(0.0, e.value - e.sigma)), num(e.value + e.sigma)}
                                : nlohmann::json(nullptr)},
            {"resolved", e.resolved},
            {"upper", num(e.resolved ? NAN : e.upper)},
            {"unit", unit},
            {"display", num(e.value * display)},
            {"display_unit", display_unit}};
}

nlohmann::json axis_json(const AxisResult &a, double rate)
{
    using nlohmann::json;
    // Display units: deg/sqrt(h), deg/h, deg/h/sqrt(h) for a gyro (from rad);
    // micro-g/sqrt(Hz), micro-g, m/s/sqrt(h) for an accelerometer.
    const double deg = 180.0 / M_PI;
    json j;
    j["axis"] = a.name;
    j["sensor"] = a.accel ? "accelerometer" : "gyroscope";
    j["input_unit"] = a.input_unit;
    if (!a.accel) {
        j["noise_density"] = estimate_json(a.N, deg * 60.0, "rad/s/sqrt(Hz)", "deg/sqrt(h)");
        j["random_walk"] = estimate_json(a.K, deg * std::pow(3600.0, 1.5), "rad/s^2/sqrt(Hz)", "deg/h/sqrt(h)");
        j["bias_instability"] = {{"value", num(a.bias_instability)}, {"unit", "rad/s"},
                                 {"ci68", {num(a.bi_low), num(a.bi_high)}}, {"tau", num(a.bi_tau)},
                                 {"resolved", a.bi_resolved}, {"display", num(a.bias_instability * deg * 3600.0)},
                                 {"display_unit", "deg/h"}};
    } else {
        j["noise_density"] = estimate_json(a.N, 1e6 / kG, "m/s^2/sqrt(Hz)", "micro-g/sqrt(Hz)");
        j["random_walk"] = estimate_json(a.K, 60.0, "m/s^3/sqrt(Hz)", "m/s^2/sqrt(h)");
        j["bias_instability"] = {{"value", num(a.bias_instability)}, {"unit", "m/s^2"},
                                 {"ci68", {num(a.bi_low), num(a.bi_high)}}, {"tau", num(a.bi_tau)},
                                 {"resolved", a.bi_resolved}, {"display", num(a.bias_instability * 1e6 / kG)},
                                 {"display_unit", "micro-g"}};
    }
    // The discrete standard deviation of one sample (a ROS Imu covariance's
    // diagonal is its square) and the per-sample random-walk step.
    j["discrete"] = {{"noise_sigma", num(a.N.value * std::sqrt(rate))},
                     {"noise_variance", num(a.N.value * a.N.value * rate)},
                     {"random_walk_sigma", num(a.K.value / std::sqrt(rate))}};
    j["fit"] = {{"median_rel_error", num(a.median_rel_error)}, {"worst_ratio", num(a.worst_ratio)},
                {"chi2_per_dof", num(a.chi2)}, {"tau_min", num(a.fit_tau_min)}, {"tau_max", num(a.fit_tau_max)}};
    j["closed_loop"] = {{"median_rel_error", num(a.loop_median)}, {"worst_ratio", num(a.loop_worst)},
                        {"inside_ci", num(a.loop_inside)}, {"points", a.loop_points}};
    // hours_for_random_walk_20pct: null when long enough, or when K is not
    // resolved and its bound says only "longer than this record".
    j["record"] = {{"long_enough", !std::isfinite(a.hours_needed) && !a.hours_lower_bound},
                   {"hours_for_random_walk_20pct", num(a.hours_needed)},
                   {"hours_is_lower_bound", a.hours_lower_bound}};
    auto arr = [](const std::vector<double> &v) {
        json x = json::array();
        for (double d : v)
            x.push_back(num(d));
        return x;
    };
    const double f = a.to_si;
    std::vector<double> dev = a.dev, sim = a.sim_dev, model = a.model;
    for (double &d : dev)
        d *= f;
    for (double &d : sim)
        d *= f;
    for (double &d : model)
        d *= f;
    j["allan"] = {{"unit", a.accel ? "m/s^2" : "rad/s"}, {"taus", arr(a.tau)}, {"dev", arr(dev)},
                  {"model_dev", arr(model)}, {"simulated_dev", arr(sim)}, {"edf", arr(a.edf)}};
    return j;
}

nlohmann::json summary_json(const Summary &s)
{
    using nlohmann::json;
    auto chosen = [&](const Chosen &c) {
        return json{{"value", num(c.value)}, {"sigma", num(c.sigma)}, {"from", c.from}, {"resolved", c.resolved},
                    {"written", num(c.value * s.inflate)}};
    };
    json j;
    j["file"] = s.file;
    j["samples"] = s.samples;
    j["rate_hz"] = s.rate;
    j["stamps"] = s.stamps;
    j["hours"] = s.hours;
    j["rostopic"] = s.topic.empty() ? json(nullptr) : json(s.topic);
    j["choice"] = s.choose;
    j["inflate"] = s.inflate;
    j["warnings"] = s.warnings;
    json axes = json::array();
    for (const AxisResult &a : s.gyro)
        axes.push_back(axis_json(a, s.rate));
    for (const AxisResult &a : s.accel)
        axes.push_back(axis_json(a, s.rate));
    j["axes"] = axes;
    // Both readings of each single-valued field, whichever --choose wrote.
    auto both = [&](const std::vector<AxisResult> &axes, Estimate AxisResult::*field) {
        auto one = [&](const char *how) {
            const Chosen c = choose(pointers(axes), field, how);
            return json{{"value", num(c.value)}, {"sigma", num(c.sigma)}, {"from", c.from}, {"resolved", c.resolved}};
        };
        return json{{"worst", one("worst")}, {"mean", one("mean")}};
    };
    j["worst_and_mean"]["gyroscope"] = {{"noise_density", both(s.gyro, &AxisResult::N)},
                                        {"random_walk", both(s.gyro, &AxisResult::K)}};
    if (has_accel(s))
        j["worst_and_mean"]["accelerometer"] = {{"noise_density", both(s.accel, &AxisResult::N)},
                                                {"random_walk", both(s.accel, &AxisResult::K)}};
    j["gyroscope_noise_density"] = chosen(s.gN);
    j["gyroscope_random_walk"] = chosen(s.gK);
    if (has_accel(s)) {
        j["accelerometer_noise_density"] = chosen(s.aN);
        j["accelerometer_random_walk"] = chosen(s.aK);
    }
    return j;
}

// The sensor's rate (--rate) against the stamps' rate: unfiltered decimation
// by k keeps the per-sample noise and divides the rate, so the density read
// from the record is sqrt(k) times the sensor's.
void check_rates(const Recording &rec, double option_rate, Summary &s)
{
    if (rec.gaps > 0)
        s.warnings.push_back("the time stamps show " + std::to_string(rec.gaps) + " gap(s), " +
                             std::to_string(rec.missing_samples) + " sample(s) missing: analysed as evenly spaced");
    if (rec.stamps_back > 0 || rec.stamps_repeated > 0)
        s.warnings.push_back(std::to_string(rec.stamps_back) + " stamp(s) went back and " +
                             std::to_string(rec.stamps_repeated) + " repeated the previous one");
    if (!(option_rate > 0.0) || !rec.time_rate_hz)
        return;
    const double ratio = option_rate / *rec.time_rate_hz;
    if (std::abs(ratio - 1.0) <= 0.01)
        return;
    if (ratio > 1.0) {
        const double k = std::round(ratio);
        const bool integer = k >= 2.0 && std::abs(ratio - k) < 0.02 * k;
        s.warnings.push_back(
            "the time stamps show " + fmt(*rec.time_rate_hz, "%.6g") + " Hz, not the sensor's " + fmt(option_rate, "%.6g") +
            " Hz (--rate)" +
            (integer ? ": every " + fmt(k, "%.0f") + "th sample kept, the record looks decimated" : ": samples are missing") +
            ". Decimation without a low-pass filter aliases the white noise: the noise densities here are then "
            "sqrt(" + fmt(ratio, "%.3g") + ") = " + fmt(std::sqrt(ratio), "%.3g") +
            "x the sensor's; analyse the full-rate record, or decimate with a filter");
    } else {
        s.warnings.push_back("the time stamps show " + fmt(*rec.time_rate_hz, "%.6g") + " Hz, faster than --rate " +
                             fmt(option_rate, "%.6g") + " Hz: the stamps' rate is used");
    }
}

std::string bag_topic(const ImuOptions &o)
{
    if (!o.in.topic.empty())
        return o.in.topic;
    size_t count = 0;
    if (gyrf_bag_topics(o.in.file.c_str(), nullptr, 0, &count, nullptr) != GYRF_OK || count == 0)
        return "";
    std::vector<gyrf_bag_topic> topics(count);
    for (gyrf_bag_topic &t : topics)
        t.struct_size = sizeof t;
    if (gyrf_bag_topics(o.in.file.c_str(), topics.data(), topics.size(), &count, nullptr) != GYRF_OK)
        return "";
    std::string found;
    for (std::size_t i = 0; i < count; ++i)
        if (topics[i].holds_imu) {
            if (!found.empty())
                return ""; // several: the reader would have refused without --topic
            found = topics[i].name;
        }
    return found;
}

void print_table(const Summary &s)
{
    std::printf("gyrf imu: %s, %zu samples at %.6g Hz (%.2f h)\n", s.file.c_str(), s.samples, s.rate, s.hours);
    std::printf("%-10s %-26s %-26s %-22s %-18s %s\n", "axis", "noise density (68 %)", "random walk (68 %)",
                "bias instability", "closed loop", "record");
    auto est = [](const Estimate &e) {
        if (!e.resolved)
            return "< " + fmt(e.upper, "%.3g") + " (unresolved)";
        return fmt(e.value, "%.4g") + " +- " + fmt(e.sigma, "%.2g");
    };
    auto rows = [&](const std::vector<AxisResult> &axes, const char *nu, const char *ku, const char *bu) {
        if (axes.empty())
            return;
        std::printf("  units: %s, %s, %s\n", nu, ku, bu);
        for (const AxisResult &a : axes) {
            std::string rec = !a.hours_lower_bound && !std::isfinite(a.hours_needed) ? "long enough"
                              : std::isfinite(a.hours_needed) ? (a.hours_lower_bound ? "> " : "") + fmt(a.hours_needed, "%.3g") + " h for K +-20 %"
                              : std::isnan(a.hours_needed) ? "longer (K unresolved)"
                                                            : "K out of reach";
            std::printf("%-10s %-26s %-26s %-22s %-18s %s\n", a.name.c_str(), est(a.N).c_str(), est(a.K).c_str(),
                        ((a.bi_resolved ? "" : "< ") + fmt(a.bias_instability, "%.3g") +
                         (a.bi_resolved ? " @ " + fmt(a.bi_tau, "%.3g") + " s" : ""))
                            .c_str(),
                        (fmt(100.0 * a.loop_median, "%.1f") + " % (" + fmt(a.loop_worst, "%.2f") + "x)").c_str(),
                        rec.c_str());
        }
    };
    rows(s.gyro, "rad/s/sqrt(Hz)", "rad/s^2/sqrt(Hz)", "rad/s");
    rows(s.accel, "m/s^2/sqrt(Hz)", "m/s^3/sqrt(Hz)", "m/s^2");
    auto line = [&](const char *key, const Chosen &c, const char *unit) {
        std::printf("%-28s %s %s  (%s%s)\n", key, sci(c.value * s.inflate).c_str(), unit, c.from.c_str(),
                    c.resolved ? "" : ", upper bound");
    };
    auto worst_mean = [&](const char *what, const std::vector<AxisResult> &axes, Estimate AxisResult::*field,
                          const char *unit) {
        if (axes.empty())
            return;
        const Chosen w = choose(pointers(axes), field, "worst"), m = choose(pointers(axes), field, "mean");
        std::printf("  %-26s worst %s (%s), mean %s %s\n", what, sci(w.value).c_str(), w.from.c_str(), sci(m.value).c_str(),
                    unit);
    };
    worst_mean("gyro noise density", s.gyro, &AxisResult::N, "rad/s/sqrt(Hz)");
    worst_mean("gyro random walk", s.gyro, &AxisResult::K, "rad/s^2/sqrt(Hz)");
    worst_mean("accel noise density", s.accel, &AxisResult::N, "m/s^2/sqrt(Hz)");
    worst_mean("accel random walk", s.accel, &AxisResult::K, "m/s^3/sqrt(Hz)");
    std::printf("written (--choose %s%s):\n", s.choose.c_str(),
                s.inflate != 1.0 ? (", --inflate " + fmt(s.inflate, "%g")).c_str() : "");
    line("gyroscope_noise_density", s.gN, "rad/s/sqrt(Hz)");
    line("gyroscope_random_walk", s.gK, "rad/s^2/sqrt(Hz)");
    if (has_accel(s)) {
        line("accelerometer_noise_density", s.aN, "m/s^2/sqrt(Hz)");
        line("accelerometer_random_walk", s.aK, "m/s^3/sqrt(Hz)");
    }
}

int run_imu(const ImuOptions &o)
{
    check_plot_target(o.plot);
    if (!(o.inflate >= 1.0) || !std::isfinite(o.inflate))
        throw CommandError{2, "--inflate must be a finite factor >= 1"};
    struct stat st{};
    if (o.format != "json" || !o.json) {
        if (::stat(o.out.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
            throw CommandError{2, "--out " + o.out + ": not a directory"};
    }
    const bool bag = is_bag_path(o.in.file);
    InputOptions in = o.in;
    if (bag && in.column.empty() && in.accel_column.empty()) {
        in.column = "gyro_x,gyro_y,gyro_z";
        in.accel_column = "accel_x,accel_y,accel_z";
    }
    std::unique_ptr<BusyIndicator> busy(new BusyIndicator("imu: reading " + o.in.file, o.quiet));
    Recording rec;
    try {
        rec = read_input(in, parse_scale(in.scale));
    } catch (const InputError &e) {
        // A bag type without an accelerometer: the gyro axes alone.
        if (!(bag && o.in.accel_column.empty() && std::string(e.what()).find("no accelerometer") != std::string::npos))
            throw;
        in.accel_column.clear();
        rec = read_input(in, parse_scale(in.scale));
    }
    busy.reset();
    Summary s;
    // The stamps' rate is the data's: --rate, with stamps, is the sensor's rate to compare with.
    s.rate = rec.time_rate_hz ? *rec.time_rate_hz : resolve_rate(o.in.rate, rec);
    check_rates(rec, o.in.rate, s);
    report_gaps(rec, true);
    s.stamps = stamp_json(rec);
    s.samples = rec.axes.front().values.size();
    s.hours = static_cast<double>(s.samples) / s.rate / 3600.0;
    s.file = o.in.file;
    s.choose = o.choose;
    s.inflate = o.inflate;
    if (bag)
        s.topic = bag_topic(o);
    const bool units_given = !o.in.units.empty() && o.in.units != "none";
    for (std::size_t i = 0; i < rec.axes.size(); ++i) {
        const Series &series = rec.axes[i];
        const std::string unit =
            series.unit == "m/s^2" ? series.unit : units_given || series.unit.empty() ? o.in.units : series.unit;
        if (unit != "deg/s" && unit != "rad/s" && unit != "m/s^2")
            throw CommandError{2, o.in.file + ": " + series.column +
                                      ": unit unknown: give --units deg/s or rad/s for the gyro columns (after --scale), "
                                      "--accel-column for the accelerometer ones"};
        BusyIndicator axis_busy("imu: " + series.column, o.quiet);
        AxisResult a = analyse_axis(series, unit, s.rate, o.in.file, o.seed, i, true);
        (a.accel ? s.accel : s.gyro).push_back(std::move(a));
    }
    if (s.gyro.empty())
        throw CommandError{2, o.in.file + ": no gyro axis (--column)"};
    s.gN = choose(pointers(s.gyro), &AxisResult::N, o.choose);
    s.gK = choose(pointers(s.gyro), &AxisResult::K, o.choose);
    s.aN = choose(pointers(s.accel), &AxisResult::N, o.choose);
    s.aK = choose(pointers(s.accel), &AxisResult::K, o.choose);
    // A closed loop that misses the data by more than a quarter (median) or
    // a factor 2 somewhere: the five-term model does not describe this sensor.
    for (const auto *axes : {&s.gyro, &s.accel})
        for (const AxisResult &a : *axes)
            if (a.loop_points > 0 && (a.loop_median > 0.25 || a.loop_worst > 2.0))
                s.warnings.push_back(a.name + ": the closed-loop check is poor (simulated curve " +
                                     fmt(100.0 * a.loop_median, "%.0f") + " % from the data, median; worst " +
                                     fmt(a.loop_worst, "%.2f") + "x): the noise model does not describe this axis well");
    for (const auto *axes : {&s.gyro, &s.accel})
        for (const AxisResult &a : *axes)
            if (!a.K.resolved)
                s.warnings.push_back(a.name + ": the record does not resolve the random walk K; its upper bound is "
                                               "written (a longer record would pin it)");
    for (const std::string &w : s.warnings)
        std::cerr << "gyrf: warning: " << w << "\n";

    // The parameter files as one set: all replaced, or (a write failing)
    // none, the earlier set left whole.
    const bool all = o.format == "all";
    FileSet files;
    std::vector<std::string> written;
    auto add = [&](const char *name, const std::string &text) {
        written.push_back(o.out + "/" + name);
        files.add(written.back(), text);
    };
    if (all || o.format == "kalibr")
        add("imu.yaml", kalibr_yaml(s));
    if (all || o.format == "openvins")
        add("kalibr_imu_chain.yaml", openvins_yaml(s));
    if (all || o.format == "vins")
        add("vins_imu.yaml", vins_yaml(s));
    if (all || o.format == "matlab")
        add("imu_params.m", matlab_script(s));
    const nlohmann::json j = summary_json(s);
    const std::string json_text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    if ((all || o.format == "json") && !(o.format == "json" && o.json))
        add("imu_params.json", json_text);
    files.commit();
    if (!o.quiet)
        for (const std::string &w : written)
            std::cerr << "gyrf: wrote " << w << "\n";
    if (o.json)
        std::cout << json_text;
    else
        print_table(s);

    if (!o.plot.empty()) {
        AllanPlot plot;
        plot.stat = "oadev";
        plot.unit = has_accel(s) ? "rad/s, m/s^2" : "rad/s";
        plot.title = "oadev of " + s.file.substr(s.file.find_last_of('/') + 1) + ", fitted model and closed-loop simulation";
        for (const auto *axes : {&s.gyro, &s.accel})
            for (const AxisResult &a : *axes) {
                AllanCurve c;
                c.label = a.name;
                c.tau = a.tau;
                for (double d : a.dev)
                    c.dev.push_back(d * a.to_si);
                for (double d : a.lo)
                    c.lo.push_back(d * a.to_si);
                for (double d : a.hi)
                    c.hi.push_back(d * a.to_si);
                for (double d : a.model)
                    c.model.push_back(d * a.to_si);
                for (double d : a.sim_dev)
                    c.simulated.push_back(d * a.to_si);
                plot.curves.push_back(std::move(c));
            }
        write_allan_plot(o.plot, plot);
    }
    return 0;
}

} // namespace

void add_imu_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<ImuOptions>();
    CLI::App *cmd = app.add_subcommand(
        "imu", "IMU noise parameters for Kalibr, OpenVINS, VINS, MATLAB imuSensor (all axes, intervals, closed-loop check)");
    add_input_options(cmd, o->in, "and, with --rate, checked against the sensor's rate", "for the SI conversion");
    cmd->add_option("--format", o->format, "kalibr (imu.yaml), openvins (kalibr_imu_chain.yaml), vins (vins_imu.yaml), "
                                           "matlab (imu_params.m), json (imu_params.json) or all (default)")
        ->check(CLI::IsMember({"kalibr", "openvins", "vins", "matlab", "json", "all"}));
    cmd->add_option("--choose", o->choose, "Single-valued fields: worst (largest axis; default) or mean")
        ->check(CLI::IsMember({"worst", "mean"}));
    cmd->add_option("--inflate", o->inflate, "Multiply every written noise value by X >= 1 (recorded in the files)");
    cmd->add_option("--out", o->out, "Directory the files go to (default .)");
    cmd->add_option("--plot", o->plot, "Allan curves with the fitted model and the closed-loop simulation: FILE.png|.svg|.pdf");
    add_seed_option(cmd, o->seed);
    cmd->add_flag("--json", o->json, "Print the JSON summary on stdout (with --format json, instead of writing the file)");
    cmd->add_flag("--quiet", o->quiet, "No progress indicator and no file list on stderr");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_imu(*o); }); });
}

} // namespace gyrf_tool
