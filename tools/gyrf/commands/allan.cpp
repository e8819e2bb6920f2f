#include "stamp_json.hpp"
#include "commands.hpp"

#include "choices.hpp"
#include "common.hpp"
#include "handles.hpp"
#include "input.hpp"
#include "plot.hpp"
#include "progress.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace gyrf_tool {

namespace {

struct AllanOptions {
    InputOptions in;
    std::string input = "rate";
    std::string stat = "oadev";
    bool tail = false; // taus past T/10 too
    std::string noise_names; // "nav", "tf", or "" (nav for a rate input, tf for angle)
    std::string taus = "octave";
    double ci = 0.683;
    std::string plot;
    bool json = false;
    bool csv = false;
    bool quiet = false;
};

// Noise names by power-law exponent alpha (S_y ~ f^alpha).
// The noise type at a tau by its power-law exponent alpha (PSD of the rate
// ~ f^alpha). Navigation names for a rate gyro (IEEE 952: white angle noise
// is quantization-like, white rate noise is angle random walk, flicker rate
// noise is bias instability, a random walk of the rate is rate random walk);
// the time-and-frequency names (SP 1065: PM/FM) for an angle input or on
// request (--noise-names tf).
std::string noise_name(double alpha, bool navigation, bool accelerometer = false)
{
    if (navigation && accelerometer) // IEEE Std 1293's names for an accelerometer
        switch (static_cast<int>(alpha)) {
        case 2: return "quantization";
        case 1: return "flicker velocity";
        case 0: return "velocity random walk";
        case -1: return "bias instability";
        case -2: return "acceleration random walk";
        default: return "unknown";
        }
    switch (static_cast<int>(alpha)) {
    case 2: return navigation ? "quantization" : "white PM";
    case 1: return navigation ? "flicker angle" : "flicker PM";
    case 0: return navigation ? "angle random walk" : "white FM";
    case -1: return navigation ? "bias instability" : "flicker FM";
    case -2: return navigation ? "rate random walk" : "random-walk FM";
    default: return "unknown";
    }
}

// 1 micro-g in m/s^2 (standard gravity 9.80665 m/s^2, CGPM 1901).
constexpr double kMicroG = 9.80665e-6;

std::string micro_g_text(double m_s2)
{
    char buf[48];
    std::snprintf(buf, sizeof buf, " (%.4g micro-g)", m_s2 / kMicroG);
    return buf;
}

struct TermUnit {
    const char *name;
    double factor; // from the library's base units (rate unit U/s, tau in s)
    std::string unit;
};

// IEEE Std 952 units for a rate input in deg/s or rad/s (IEEE Std 1293 names
// for an accelerometer in m/s^2); for any other input the base units of the
// rate unit "u" with time in seconds.
std::vector<TermUnit> term_units(const std::string &units)
{
    if (units == "deg/s" || units == "rad/s") {
        const std::string a = units == "deg/s" ? "deg" : "rad";
        return {{"Q", 1.0, a},
                {"N", 60.0, a + "/sqrt(h)"},
                {"B", 3600.0, a + "/h"},
                {"K", std::pow(3600.0, 1.5), a + "/h/sqrt(h)"},
                {"R", 3600.0 * 3600.0, a + "/h^2"}};
    }
    if (units == "m/s^2") {
        // An accelerometer: velocity quantization, velocity random walk (VRW),
        // bias instability, acceleration random walk, acceleration ramp.
        return {{"Q", 1.0, "m/s"},
                {"N", 60.0, "m/s/sqrt(h)"},
                {"B", 1.0, "m/s^2"},
                {"K", 60.0, "m/s^2/sqrt(h)"},
                {"R", 3600.0, "m/s^2/h"}};
    }
    return {{"Q", 1.0, "u*s"}, {"N", 1.0, "u*sqrt(s)"}, {"B", 1.0, "u"}, {"K", 1.0, "u/sqrt(s)"}, {"R", 1.0, "u/s"}};
}

// --taus: octave|decade|all|N (points per decade)|t1,t2,... (seconds).
void configure_taus(AllanHandle &a, const std::string &spec, double rate)
{
    if (spec == "octave" || spec == "decade" || spec == "all") {
        a.set(GYRF_ALLAN_PARAM_TAUS, spec == "octave" ? GYRF_ALLAN_TAUS_OCTAVE
                                     : spec == "decade" ? GYRF_ALLAN_TAUS_DECADE
                                                        : GYRF_ALLAN_TAUS_ALL);
        return;
    }
    if (spec.find(',') == std::string::npos && !spec.empty() &&
        spec.find_first_not_of("0123456789") == std::string::npos) {
        const int per = spec.size() > 4 ? 100000 : std::stoi(spec);
        if (per < 1 || per > 1000)
            throw CommandError{2, "--taus: points per decade must be 1..1000, got " + spec};
        a.set(GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_PER_DECADE);
        a.set(GYRF_ALLAN_PARAM_POINTS_PER_DECADE, per);
        return;
    }
    std::vector<double> m;
    std::stringstream ss(spec);
    std::string item;
    while (std::getline(ss, item, ',')) {
        char *end = nullptr;
        const double t = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !std::isfinite(t) || !(t > 0.0))
            throw CommandError{2, "--taus: not a positive tau in seconds: \"" + item + "\""};
        const double af = t * rate;
        const double r = std::round(af);
        if (r < 1.0 || std::abs(af - r) > 1e-6 * std::max(1.0, af))
            throw CommandError{2, "--taus: " + item + " s is not a multiple of the sample period " +
                                      std::to_string(1.0 / rate) + " s"};
        m.push_back(r);
    }
    // One row per tau, in increasing order, whatever order and repeats the
    // list had.
    const std::size_t given = m.size();
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    if (m.size() < given)
        std::cerr << "gyrf: --taus: " << given - m.size() << " repeated tau(s) analysed once\n";
    a.set(GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_EXPLICIT);
    if (gyrf_allan_set_taus(a.h, m.data(), m.size()) != GYRF_OK)
        throw CommandError{2, gyrf_allan_last_error(a.h)};
}

// Analyses one axis: prints its table (text/CSV) and returns its JSON object;
// fills *curve for a plot. multi: several axes (CSV rows get the axis name).
nlohmann::json allan_axis(const AllanOptions &o, const Series &series, double rate, bool multi, bool first,
                          AllanCurve *curve)
{
    AllanHandle a;
    a.set(GYRF_ALLAN_PARAM_STAT, family_value(gyrf_allan_stat_from_name, o.stat));
    a.set(GYRF_ALLAN_PARAM_INPUT, o.input == "rate" ? GYRF_ALLAN_INPUT_RATE : GYRF_ALLAN_INPUT_ANGLE);
    a.set(GYRF_ALLAN_PARAM_CI_LEVEL, o.ci);
    if (o.tail)
        a.set(GYRF_ALLAN_PARAM_TAU_LIMIT, 0.5);
    configure_taus(a, o.taus, rate);
    const gyrf_status st = gyrf_allan_compute(a.h, series.values.data(), series.values.size(), rate);
    if (st != GYRF_OK) {
        const std::string detail = with_source_line(gyrf_allan_last_error(a.h), "sample ", series);
        throw CommandError{exit_status_of(st), o.in.file + ": " + status_message(st, detail)};
    }
    const auto tau = a.array(GYRF_ALLAN_TAU), dev = a.array(GYRF_ALLAN_DEV),
               lo = a.array(GYRF_ALLAN_CI_LOW), hi = a.array(GYRF_ALLAN_CI_HIGH),
               edf = a.array(GYRF_ALLAN_EDF), count = a.array(GYRF_ALLAN_COUNT),
               alpha = a.array(GYRF_ALLAN_ALPHA), skipped = a.array(GYRF_ALLAN_SKIPPED_AF);
    if (!skipped.empty()) {
        std::cerr << "gyrf: warning: " << skipped.size() << " tau(s) outside 1.." << "n/2 sample periods skipped:";
        for (double m : skipped)
            std::cerr << " " << m / rate << " s";
        std::cerr << "\n";
    }
    // --units names the (scaled) values' unit; without it a bag's channel carries its own.
    const bool units_given = !o.in.units.empty() && o.in.units != "none";
    // An accelerometer axis (--accel-column, a bag's accel_*) is m/s^2 whatever --units says of the gyro.
    const std::string axis_units =
        series.unit == "m/s^2" ? series.unit : units_given || series.unit.empty() ? o.in.units : series.unit;
    const bool accelerometer = axis_units == "m/s^2";
    const std::vector<TermUnit> units = term_units(axis_units);
    const bool rate_gyro = o.input == "rate";
    const bool navigation_names = o.noise_names == "nav" || (o.noise_names.empty() && rate_gyro);
    struct Term {
        double value, sigma;
        bool ok;
        bool resolved; // the record resolves it (else `upper` bounds it)
        double upper;
    };
    auto term = [&](gyrf_noise_method m, int k) {
        Term t{0.0, NAN, false, false, NAN};
        t.ok = gyrf_allan_noise(a.h, m, static_cast<gyrf_noise_term>(k), &t.value, &t.sigma) == GYRF_OK;
        t.resolved = t.ok;
        if (m == GYRF_NOISE_FIT && t.ok) {
            int res = 0;
            if (gyrf_allan_noise_bound(a.h, static_cast<gyrf_noise_term>(k), &res, &t.upper) == GYRF_OK)
                t.resolved = res != 0;
        }
        const double f = units[static_cast<std::size_t>(k)].factor;
        t.value *= f;
        t.sigma *= f;
        t.upper *= f;
        return t;
    };
    auto fit_figure = [&](gyrf_allan_fit_key key) {
        double v = NAN;
        gyrf_allan_fit_get(a.h, key, &v);
        return v;
    };
    const double bi_factor = units[GYRF_NOISE_B].factor;
    const std::vector<double> model_dev = rate_gyro ? a.array(GYRF_ALLAN_MODEL_DEV) : std::vector<double>{};
    const std::string unit_label = axis_units.empty() ? "input unit" : axis_units;
    if (curve) {
        curve->label = series.column;
        curve->tau = tau;
        curve->dev = dev;
        curve->lo = lo;
        curve->hi = hi;
        curve->model = model_dev;
        double bi_tau = NAN, bi_resolved = 0.0;
        gyrf_allan_fit_get(a.h, GYRF_FIT_BIAS_INSTABILITY_TAU, &bi_tau);
        gyrf_allan_fit_get(a.h, GYRF_FIT_BIAS_INSTABILITY_RESOLVED, &bi_resolved);
        if (rate_gyro && bi_resolved == 1.0)
            for (std::size_t i = 0; i < tau.size(); ++i)
                if (tau[i] == bi_tau) {
                    curve->floor_tau = tau[i];
                    curve->floor_dev = dev[i];
                }
        if (rate_gyro)
            for (int k = 0; k < 5; ++k) {
                Term t{0.0, NAN, false, false, NAN};
                t.ok = gyrf_allan_noise(a.h, GYRF_NOISE_FIT, static_cast<gyrf_noise_term>(k), &t.value, &t.sigma) == GYRF_OK;
                int res = 0;
                double up = NAN;
                if (!t.ok || gyrf_allan_noise_bound(a.h, static_cast<gyrf_noise_term>(k), &res, &up) != GYRF_OK || !res)
                    continue; // asymptotes only of the terms the record resolves
                curve->terms[static_cast<std::size_t>(k)] = t.value; // base units: the plot's axes are tau in s
                const Term shown = term(GYRF_NOISE_FIT, k);
                char label[128];
                std::snprintf(label, sizeof label, "%s = %.3g +- %.2g %s", units[static_cast<std::size_t>(k)].name,
                              shown.value, shown.sigma, units[static_cast<std::size_t>(k)].unit.c_str());
                curve->term_labels[static_cast<std::size_t>(k)] = label;
            }
    }

    if (o.csv) {
        if (first)
            std::printf("%stau,dev,ci_low,ci_high,edf,count\n", multi ? "axis," : "");
        for (std::size_t i = 0; i < tau.size(); ++i) {
            const std::string row = (multi ? series.column + "," : std::string()) + shortest(tau[i]) + "," + shortest(dev[i]) +
                                    "," + shortest(lo[i]) + "," + shortest(hi[i]) + "," + shortest(edf[i]) + "," +
                                    shortest(count[i]) + "\n";
            std::fputs(row.c_str(), stdout);
        }
        return nullptr;
    }
    using nlohmann::json;
    if (o.json) {
        auto arr = [](const std::vector<double> &v) {
            json j = json::array();
            for (double x : v)
                j.push_back(std::isfinite(x) ? json(x) : json(nullptr));
            return j;
        };
        json j;
        j["statistic"] = o.stat;
        j["input"] = o.input;
        j["file"] = o.in.file;
        j["column"] = series.column;
        j["n"] = series.values.size();
        j["rate_hz"] = rate;
        j["units"] = axis_units.empty() ? json(nullptr) : json(axis_units);
        j["ci_level"] = o.ci;
        j["taus"] = arr(tau);
        j["dev"] = arr(dev);
        j["ci_low"] = arr(lo);
        j["ci_high"] = arr(hi);
        j["edf"] = arr(edf);
        j["count"] = arr(count);
        j["simple_error"] = arr(a.array(GYRF_ALLAN_SIMPLE_ERROR));
        json names = json::array();
        for (double al : alpha)
            names.push_back(noise_name(al, navigation_names, accelerometer));
        j["noise_type"] = names;
        j["alpha"] = arr(alpha);
        json skipped_taus = json::array();
        for (double m : skipped)
            skipped_taus.push_back(m / rate);
        j["skipped_taus"] = skipped_taus;
        if (rate_gyro) {
            for (int method = 0; method < 2; ++method) {
                json block;
                for (int k = 0; k < 5; ++k) {
                    const Term t = term(static_cast<gyrf_noise_method>(method), k);
                    block[units[static_cast<std::size_t>(k)].name] = {
                        {"value", t.ok ? json(t.value) : json(nullptr)},
                        {"unit", units[static_cast<std::size_t>(k)].unit},
                        {"sigma", t.ok && std::isfinite(t.sigma) ? json(t.sigma) : json(nullptr)},
                        {"resolved", t.resolved},
                        {"upper", !t.resolved && std::isfinite(t.upper) ? json(t.upper) : json(nullptr)}};
                }
                j["noise"][method == 0 ? "fit" : "slopes"] = block;
            }
            auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
            j["noise"]["bias_instability"] = {
                {"value", num(fit_figure(GYRF_FIT_BIAS_INSTABILITY) * bi_factor)},
                {"unit", units[GYRF_NOISE_B].unit},
                {"tau", num(fit_figure(GYRF_FIT_BIAS_INSTABILITY_TAU))},
                {"ci_low", num(fit_figure(GYRF_FIT_BIAS_INSTABILITY_LOW) * bi_factor)},
                {"ci_high", num(fit_figure(GYRF_FIT_BIAS_INSTABILITY_HIGH) * bi_factor)},
                {"resolved", fit_figure(GYRF_FIT_BIAS_INSTABILITY_RESOLVED) == 1.0}};
            if (accelerometer) // the datasheet unit beside SI: 1 g = 9.80665 m/s^2 (standard gravity, CGPM 1901)
                j["noise"]["bias_instability"]["value_micro_g"] =
                    num(fit_figure(GYRF_FIT_BIAS_INSTABILITY) * bi_factor / kMicroG);
            j["noise"]["model_dev"] = arr(model_dev);
            j["noise"]["goodness_of_fit"] = {
                {"chi2_per_dof", num(fit_figure(GYRF_FIT_CHI2_PER_DOF))},
                {"dof", num(fit_figure(GYRF_FIT_DOF))},
                {"model_error", num(fit_figure(GYRF_FIT_MODEL_ERROR))},
                {"median_rel_error", num(fit_figure(GYRF_FIT_MEDIAN_REL_ERROR))},
                {"worst_ratio", num(fit_figure(GYRF_FIT_WORST_RATIO))},
                {"tau_min", num(fit_figure(GYRF_FIT_TAU_MIN))},
                {"tau_max", num(fit_figure(GYRF_FIT_TAU_MAX))}};
        } else {
            j["noise"] = nullptr; // IEEE 952 terms are defined for a rate input
        }
        return j;
    }
    if (multi)
        std::printf("%s== axis %s ==\n", first ? "" : "\n", series.column.c_str());
    std::printf("gyrf allan: %s, %s, %zu samples at %g Hz (%.1f s), %s of the %s, %.1f %% intervals\n",
                o.in.file.c_str(), series.column.c_str(), series.values.size(), rate,
                static_cast<double>(series.values.size()) / rate, o.stat.c_str(), o.input.c_str(), 100.0 * o.ci);
    std::printf("%12s %14s %14s %14s %10s %10s  %s\n", "tau [s]", "dev", "ci_low", "ci_high", "edf", "count", "noise");
    for (std::size_t i = 0; i < tau.size(); ++i)
        std::printf("%12.6g %14.6g %14.6g %14.6g %10.4g %10.0f  %s\n", tau[i], dev[i], lo[i], hi[i], edf[i],
                    count[i], noise_name(alpha[i], navigation_names, accelerometer).c_str());
    std::printf("(dev in %s%s)\n", unit_label.c_str(), o.stat == "tdev" ? " x s" : "");
    if (rate_gyro) {
        std::printf("%-31s %-28s %-28s\n", accelerometer ? "IEEE Std 1293 noise terms" : "IEEE Std 952 noise terms",
                    "weighted fit", "slope lines");
        const char *gyro_labels[5] = {"quantization Q", "angle random walk N", "bias instability B", "rate random walk K",
                                      "rate ramp R"};
        const char *accel_labels[5] = {"quantization Q", "velocity random walk N", "bias instability B",
                                       "accel. random walk K", "accel. ramp R"};
        const char *const *labels = accelerometer ? accel_labels : gyro_labels;
        for (int k = 0; k < 5; ++k) {
            const Term f = term(GYRF_NOISE_FIT, k), s = term(GYRF_NOISE_SLOPES, k);
            char fb[64], sb[64];
            if (f.ok && !f.resolved && std::isfinite(f.upper))
                std::snprintf(fb, sizeof fb, "< %.2g (not resolved)", f.upper);
            else
                std::snprintf(fb, sizeof fb, f.ok ? "%.4g +- %.2g" : "-", f.value, f.sigma);
            std::snprintf(sb, sizeof sb, s.ok ? "%.4g +- %.2g" : "-", s.value, s.sigma);
            std::printf("  %-22s %-28s %-28s %s\n", labels[k], fb, sb, units[static_cast<std::size_t>(k)].unit.c_str());
        }
        const double bi = fit_figure(GYRF_FIT_BIAS_INSTABILITY) * bi_factor;
        // The floor's divisor: the square root of the statistic's flicker
        // response (gyrf-allan.h; 0.664 for the Allan family).
        char how[48];
        std::snprintf(how, sizeof how, "floor / %.3f", fit_figure(GYRF_FIT_BIAS_INSTABILITY_DIVISOR));
        if (std::isnan(fit_figure(GYRF_FIT_BIAS_INSTABILITY_DIVISOR)))
            std::printf("  bias instability, datasheet: not read from %s (its bias is not corrected)\n",
                        o.stat.c_str());
        else if (fit_figure(GYRF_FIT_BIAS_INSTABILITY_RESOLVED) == 1.0)
            std::printf("  bias instability, datasheet (%s): %.4g %s%s at tau = %.4g s, interval [%.4g, %.4g]\n", how, bi,
                        units[GYRF_NOISE_B].unit.c_str(), accelerometer ? micro_g_text(bi).c_str() : "",
                        fit_figure(GYRF_FIT_BIAS_INSTABILITY_TAU), fit_figure(GYRF_FIT_BIAS_INSTABILITY_LOW) * bi_factor,
                        fit_figure(GYRF_FIT_BIAS_INSTABILITY_HIGH) * bi_factor);
        else
            std::printf("  bias instability, datasheet (%s): < %.4g %s (the curve has no floor in this record)\n", how, bi,
                        units[GYRF_NOISE_B].unit.c_str());
        char discrepancy[64] = "";
        if (fit_figure(GYRF_FIT_MODEL_ERROR) > 0)
            std::snprintf(discrepancy, sizeof discrepancy, ", model discrepancy %.2g %% per point",
                          100.0 * fit_figure(GYRF_FIT_MODEL_ERROR));
        if (std::isnan(fit_figure(GYRF_FIT_MEDIAN_REL_ERROR)) && std::isnan(fit_figure(GYRF_FIT_BIAS_INSTABILITY_DIVISOR)))
            std::printf("  fit: none (no noise term is read from %s)\n", o.stat.c_str());
        else
            std::printf("  fit: curve within %.1f %% of the data (median; worst %.2fx) over taus %.4g-%.4g s; chi2/dof %.3g%s\n",
                    100.0 * fit_figure(GYRF_FIT_MEDIAN_REL_ERROR), fit_figure(GYRF_FIT_WORST_RATIO),
                    fit_figure(GYRF_FIT_TAU_MIN), fit_figure(GYRF_FIT_TAU_MAX), fit_figure(GYRF_FIT_CHI2_PER_DOF),
                    discrepancy);
    }
    return nullptr;
}

int run_allan(const AllanOptions &o)
{
    check_plot_target(o.plot);
    if (!(o.ci > 0.0 && o.ci < 1.0))
        throw CommandError{2, "--ci must be in (0, 1)"};
    const double scale = parse_scale(o.in.scale);
    std::unique_ptr<BusyIndicator> busy(new BusyIndicator("allan: reading " + o.in.file, o.quiet));
    const Recording rec = read_input(o.in, scale);
    busy.reset();
    const double rate = resolve_rate(o.in.rate, rec);
    report_gaps(rec, true);
    const bool multi = rec.axes.size() > 1;
    AllanPlot plot;
    plot.stat = o.stat;
    {
        char level[32];
        std::snprintf(level, sizeof level, "%.3g %%", 100.0 * o.ci);
        plot.ci_label = level;
    }
    const bool units_given = !o.in.units.empty() && o.in.units != "none";
    auto unit_of = [&](const Series &s) {
        return s.unit == "m/s^2" ? s.unit : units_given || s.unit.empty() ? o.in.units : s.unit;
    };
    plot.unit = unit_of(rec.axes[0]);
    for (const Series &s : rec.axes)
        if (unit_of(s) != plot.unit && plot.unit.find(", ") == std::string::npos)
            plot.unit += ", " + unit_of(s); // gyro and accelerometer axes on one plot
    plot.title = o.stat + " of " + rec.file.substr(rec.file.find_last_of('/') + 1) + " (" + std::to_string(rec.axes[0].values.size()) +
                 " samples at " + std::to_string(static_cast<int>(std::lround(rate))) + " Hz)";
    plot.curves.resize(rec.axes.size());
    nlohmann::json all = nlohmann::json::array();
    for (std::size_t i = 0; i < rec.axes.size(); ++i) {
        BusyIndicator axis_busy("allan: " + rec.axes[i].column, o.quiet);
        all.push_back(allan_axis(o, rec.axes[i], rate, multi, i == 0, o.plot.empty() ? nullptr : &plot.curves[i]));
    }
    if (o.json)
        std::cout << (multi ? nlohmann::json{{"file", o.in.file}, {"stamps", stamp_json(rec)}, {"axes", all}}
                            : with_stamps(all[0], rec)).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    if (!o.plot.empty())
        write_allan_plot(o.plot, plot);
    return 0;
}

} // namespace

void add_allan_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<AllanOptions>();
    CLI::App *cmd = app.add_subcommand("allan", "Allan deviation with confidence intervals and IEEE 952 noise terms");
    add_input_options(cmd, o->in, "gaps reported", "for the noise-term units");
    cmd->add_option("--input", o->input, "rate (gyro output, default) or angle (integrated output)")
        ->check(CLI::IsMember({"rate", "angle"}));
    add_choice_option(cmd, "--stat", o->stat, gyrf_allan_stat_name);
    cmd->add_option("--taus", o->taus, "octave (default), decade, all, N points per decade, or t1,t2,... in s (one tau: t1,)");
    cmd->add_flag("--tail", o->tail,
                  "Also the taus past T/10 up to the statistic's limit (their EDF falls to a few units; terms never rest on EDF < 5)");
    cmd->add_option("--noise-names", o->noise_names,
                    "Noise-type names: nav (angle random walk, bias instability, ...; default for a rate input) or tf "
                    "(white FM, flicker FM, ...; default for an angle input)")
        ->check(CLI::IsMember({"nav", "tf"}));
    cmd->add_option("--ci", o->ci, "Confidence level of the intervals (default 0.683)");
    cmd->add_option("--plot", o->plot, "Write the deviation, its band and the fitted terms to FILE.png|.svg|.pdf");
    auto *json = cmd->add_flag("--json", o->json, "Print one JSON object");
    cmd->add_flag("--quiet", o->quiet, "No progress indicator on stderr");
    cmd->add_flag("--csv", o->csv, "Print CSV: tau,dev,ci_low,ci_high,edf,count")->excludes(json);
    cmd->callback([o, exit_status] {
        if (o->in.units == "none") // the same as not naming a unit
            o->in.units.clear();
        *exit_status = run_command([&] { return run_allan(*o); });
    });
}

} // namespace gyrf_tool
