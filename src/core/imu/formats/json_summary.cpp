// imu_params.json: everything the other files are made from, per axis with
// intervals, in SI with a display unit beside (docs/imu-params.md lists the
// fields). Written with nlohmann-json: numbers in the "C" locale, non-finite
// values as null.
#include "imu/imu_characterisation.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace gyrf::core::imu {

namespace {

using nlohmann::json;

constexpr double kG = 9.80665; // standard gravity, m/s^2 (CGPM 1901)

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json estimate_json(const Estimate &e, double display, const std::string &unit, const std::string &display_unit)
{
    return {{"value", num(e.value)},
            {"sigma", num(e.resolved ? e.sigma : NAN)},
            {"ci68", e.resolved ? json{num(std::max(0.0, e.value - e.sigma)), num(e.value + e.sigma)} : json(nullptr)},
            {"resolved", e.resolved},
            {"upper", num(e.resolved ? NAN : e.upper)},
            {"unit", unit},
            {"display", num(e.value * display)},
            {"display_unit", display_unit}};
}

const char *unit_name(AxisUnit u)
{
    return u == AxisUnit::deg_s ? "deg/s" : u == AxisUnit::rad_s ? "rad/s" : "m/s^2";
}

json axis_json(const AxisCharacterisation &a, double rate)
{
    // Display units: deg/sqrt(h), deg/h, deg/h/sqrt(h) for a gyro (from rad);
    // micro-g/sqrt(Hz), micro-g, m/s/sqrt(h) for an accelerometer.
    const double deg = 180.0 / M_PI;
    json j;
    j["axis"] = a.name;
    j["sensor"] = a.accel ? "accelerometer" : "gyroscope";
    j["input_unit"] = unit_name(a.unit);
    // display: the value in display_unit, computed by the caller in the
    // order the earlier releases did (the last digit stays the same).
    auto bias = [&](const char *unit, double display, const char *display_unit) {
        return json{{"value", num(a.bias_instability)}, {"unit", unit}, {"ci68", {num(a.bi_low), num(a.bi_high)}},
                    {"tau", num(a.bi_tau)}, {"resolved", a.bi_resolved},
                    {"display", num(display)}, {"display_unit", display_unit}};
    };
    if (!a.accel) {
        j["noise_density"] = estimate_json(a.N, deg * 60.0, "rad/s/sqrt(Hz)", "deg/sqrt(h)");
        j["random_walk"] = estimate_json(a.K, deg * std::pow(3600.0, 1.5), "rad/s^2/sqrt(Hz)", "deg/h/sqrt(h)");
        j["bias_instability"] = bias("rad/s", a.bias_instability * deg * 3600.0, "deg/h");
    } else {
        j["noise_density"] = estimate_json(a.N, 1e6 / kG, "m/s^2/sqrt(Hz)", "micro-g/sqrt(Hz)");
        j["random_walk"] = estimate_json(a.K, 60.0, "m/s^3/sqrt(Hz)", "m/s^2/sqrt(h)");
        j["bias_instability"] = bias("m/s^2", a.bias_instability * 1e6 / kG, "micro-g");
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
    auto si = [&](const std::vector<double> &v) {
        json x = json::array();
        for (double d : v)
            x.push_back(num(d * a.to_si));
        return x;
    };
    json taus = json::array(), edf = json::array();
    for (double d : a.tau)
        taus.push_back(num(d));
    for (double d : a.edf)
        edf.push_back(num(d));
    j["allan"] = {{"unit", a.accel ? "m/s^2" : "rad/s"}, {"taus", taus}, {"dev", si(a.dev)},
                  {"model_dev", si(a.model)}, {"simulated_dev", si(a.sim_dev)}, {"edf", edf}};
    return j;
}

json stamps_json(const RecordInfo &r)
{
    return r.stamps ? stamp_figures_json(*r.stamps) : json(nullptr);
}

} // namespace

std::string write_json_summary(const ImuCharacterisation &c)
{
    const double rate = c.record.rate_hz;
    auto chosen = [&](const Chosen &v) {
        return json{{"value", num(v.value)}, {"sigma", num(v.sigma)}, {"from", v.from}, {"resolved", v.resolved},
                    {"written", num(v.value * c.inflate)}};
    };
    json j;
    j["file"] = c.record.file;
    j["samples"] = c.samples();
    j["rate_hz"] = rate;
    j["stamps"] = stamps_json(c.record);
    j["hours"] = c.hours();
    j["rostopic"] = c.record.topic.empty() ? json(nullptr) : json(c.record.topic);
    j["choice"] = c.choice == Choice::worst ? "worst" : "mean";
    j["inflate"] = c.inflate;
    j["warnings"] = c.warnings();
    json axes = json::array();
    for (const AxisCharacterisation &a : c.gyro)
        axes.push_back(axis_json(a, rate));
    for (const AxisCharacterisation &a : c.accel)
        axes.push_back(axis_json(a, rate));
    j["axes"] = axes;
    // Both readings of each single-valued field, whichever choice was written.
    auto both = [&](bool accelerometer, bool random_walk) {
        auto one = [&](Choice how) {
            const Chosen v = c.choose(accelerometer, random_walk, how);
            return json{{"value", num(v.value)}, {"sigma", num(v.sigma)}, {"from", v.from}, {"resolved", v.resolved}};
        };
        return json{{"worst", one(Choice::worst)}, {"mean", one(Choice::mean)}};
    };
    j["worst_and_mean"]["gyroscope"] = {{"noise_density", both(false, false)}, {"random_walk", both(false, true)}};
    if (!c.accel.empty())
        j["worst_and_mean"]["accelerometer"] = {{"noise_density", both(true, false)}, {"random_walk", both(true, true)}};
    j["gyroscope_noise_density"] = chosen(c.chosen(false, false));
    j["gyroscope_random_walk"] = chosen(c.chosen(false, true));
    if (!c.accel.empty()) {
        j["accelerometer_noise_density"] = chosen(c.chosen(true, false));
        j["accelerometer_random_walk"] = chosen(c.chosen(true, true));
    }
    return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

} // namespace gyrf::core::imu
