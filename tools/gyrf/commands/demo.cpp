// `gyrf demo`: the whole method on a real recording (by default the bundled
// MPU6050 one): identify the drift model (pre-treatment, order by BIC, ML
// noise split), filter with every estimator, Allan-analyse the raw and the
// filtered output, print a compact report and write the plots.
#include "commands.hpp"

#include "choices.hpp"
#include "common.hpp"
#include "handles.hpp"
#include "input.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "sim.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace gyrf_tool {

namespace {

constexpr const char *kBundled = "mpu6050-imucal-7min.csv.gz";

struct DemoOptions {
    // column, scale, units: "" until given; the defaults depend on the file
    // (run_demo: the bundled file's gx, 1/131, deg/s apply to it alone).
    std::string file, column, scale, out = "gyrf-demo", units;
    double rate = 0.0;
    std::size_t particles = 200;
    std::uint64_t seed = 1;
    bool json = false, quiet = false, no_plots = false;
};

bool exists(const std::string &path)
{
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

// The bundled recording: installed beside the tool (<exe>/../share/gyrf), at
// the configured install prefix, or in the source tree (running from a build).
std::string bundled_recording()
{
    std::vector<std::string> candidates;
    char exe[4096];
    const ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    std::string exe_dir;
    if (len > 0) {
        exe_dir.assign(exe, static_cast<std::size_t>(len));
        exe_dir = exe_dir.substr(0, exe_dir.find_last_of('/'));
        candidates.push_back(exe_dir + "/../share/gyrf/" + kBundled);
    }
    candidates.push_back(std::string(GYRF_DATA_INSTALL_DIR) + "/" + kBundled);
    // An uninstalled build: the source tree's data/. This file's path as the
    // compiler saw it is relative to the build directory (Meson passes sources
    // so), and the tool sits in <build>/tools/gyrf: together they find the
    // source tree without compiling its absolute path in (a package built in
    // two folders stays bit-identical).
    const std::string file = __FILE__, tail = "tools/gyrf/commands/demo.cpp";
    if (!exe_dir.empty() && file.size() >= tail.size() &&
        file.compare(file.size() - tail.size(), tail.size(), tail) == 0) {
        const std::string root = file.substr(0, file.size() - tail.size());
        candidates.push_back((!root.empty() && root[0] == '/' ? root : exe_dir + "/../../" + root) + "data/" + kBundled);
    }
    for (const auto &c : candidates)
        if (exists(c))
            return c;
    throw CommandError{1, std::string("the bundled recording ") + kBundled + " is not installed (looked in " +
                              candidates.front() + " and " + candidates.back() + "); give a FILE"};
}

struct AllanOut {
    std::vector<double> tau, dev, lo, hi, model;
    double q = 0, q_s = NAN, n = 0, n_s = NAN, b = 0, b_s = NAN, k = 0, k_s = NAN;
    bool n_resolved = false, b_resolved = false;
    double n_upper = NAN, b_upper = NAN;
    // Datasheet bias instability (floor / 0.664) and how well the fit follows the curve.
    double bi = NAN, bi_tau = NAN, median_rel = NAN, worst = NAN;
    bool bi_resolved = false;
};

AllanOut allan_of(const double *x, std::size_t n, double rate)
{
    AllanHandle h;
    gyrf_allan *a = h.h;
    const gyrf_status st = gyrf_allan_compute(a, x, n, rate);
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), std::string("Allan analysis failed: ") + gyrf_allan_last_error(a)};
    AllanOut o;
    o.tau = h.array(GYRF_ALLAN_TAU);
    o.dev = h.array(GYRF_ALLAN_DEV);
    o.lo = h.array(GYRF_ALLAN_CI_LOW);
    o.hi = h.array(GYRF_ALLAN_CI_HIGH);
    gyrf_allan_noise(a, GYRF_NOISE_FIT, GYRF_NOISE_Q, &o.q, &o.q_s);
    gyrf_allan_noise(a, GYRF_NOISE_FIT, GYRF_NOISE_N, &o.n, &o.n_s);
    gyrf_allan_noise(a, GYRF_NOISE_FIT, GYRF_NOISE_B, &o.b, &o.b_s);
    gyrf_allan_noise(a, GYRF_NOISE_FIT, GYRF_NOISE_K, &o.k, &o.k_s);
    int res = 0;
    gyrf_allan_noise_bound(a, GYRF_NOISE_N, &res, &o.n_upper);
    o.n_resolved = res != 0;
    gyrf_allan_noise_bound(a, GYRF_NOISE_B, &res, &o.b_upper);
    o.b_resolved = res != 0;
    o.model = h.array(GYRF_ALLAN_MODEL_DEV);
    o.bi = h.fit(GYRF_FIT_BIAS_INSTABILITY);
    o.bi_tau = h.fit(GYRF_FIT_BIAS_INSTABILITY_TAU);
    o.bi_resolved = h.fit(GYRF_FIT_BIAS_INSTABILITY_RESOLVED) == 1.0;
    o.median_rel = h.fit(GYRF_FIT_MEDIAN_REL_ERROR);
    o.worst = h.fit(GYRF_FIT_WORST_RATIO);
    return o;
}

int run_demo(const DemoOptions &o)
{
    const auto t_start = std::chrono::steady_clock::now();
    const bool bundled = o.file.empty();
    const std::string file = bundled ? bundled_recording() : o.file;
    // The bundled file is MPU6050 counts (gx; /131 gives deg/s at +-250 deg/s);
    // another file is read as every command reads it: the first numeric
    // column, unscaled, in its own unit unless --units names it.
    const std::string column = !o.column.empty() ? o.column : bundled ? "gx" : "";
    const double scale = parse_scale(!o.scale.empty() ? o.scale : bundled ? "1/131" : "1");
    const std::string units = !o.units.empty() ? o.units : bundled ? "deg/s" : "none";
    const Series series = read_series(file, column, scale);
    const double rate = resolve_rate(o.rate, series);
    const std::size_t n = series.values.size();
    const bool per_s = units != "none";
    const std::string unit = per_s ? units : "input unit";
    const double to_n = per_s ? 60.0 : 1.0, to_b = per_s ? 3600.0 : 1.0; // U/sqrt(h), U/h
    const std::string base = per_s ? units.substr(0, units.find('/')) : "u";
    const std::string n_unit_s = per_s ? base + "/sqrt(h)" : "u*sqrt(s)", b_unit_s = per_s ? base + "/h" : "u";
    const char *n_unit = n_unit_s.c_str(), *b_unit = b_unit_s.c_str();

    // 1. Identification: pre-treatment, order by BIC (1..4), exact ML of AR(p) + white noise.
    ArHandle h;
    gyrf_ar *ar = h.h;
    h.set(GYRF_AR_PARAM_METHOD, GYRF_AR_MAX_LIKELIHOOD);
    h.set(GYRF_AR_PARAM_MAX_ORDER, 4);
    h.set(GYRF_AR_PARAM_DETREND, GYRF_DETREND_MEAN);
    h.set(GYRF_AR_PARAM_OUTLIERS, GYRF_OUTLIERS_FLAG);
    const auto t_id = std::chrono::steady_clock::now();
    const gyrf_status st = gyrf_ar_identify(ar, series.values.data(), n, rate);
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), file + ": identification failed: " + gyrf_ar_last_error(ar)};
    const double id_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_id).count();
    Model model;
    model.a = h.array(GYRF_AR_COEF);
    model.q = h.get(GYRF_AR_NOISE_VAR);
    model.r = h.get(GYRF_AR_MEASUREMENT_VAR);
    const double mean = h.get(GYRF_AR_MEAN);
    const double r_used = model.r > 0.0 ? model.r : 1e-6 * model.q; // particle filters need var(v) > 0
    IdentifyPlot id_plot;
    id_plot.column = series.column;
    id_plot.residuals = h.array(GYRF_AR_RESIDUALS);
    id_plot.roots_real = h.array(GYRF_AR_ROOTS_REAL);
    id_plot.roots_imag = h.array(GYRF_AR_ROOTS_IMAG);
    id_plot.lb_lags = static_cast<int>(h.get(GYRF_AR_LJUNG_BOX_LAGS));
    id_plot.lb_p = h.get(GYRF_AR_LJUNG_BOX_P);
    id_plot.order = static_cast<int>(model.a.size());

    // 2. Every estimator on the mean-removed series (mean added back).
    std::vector<double> y(series.values);
    for (double &v : y)
        v -= mean;
    struct Run {
        gyrf_method method;
        std::vector<double> est, sd;
        double seconds = 0.0;
        AllanOut allan;
        std::uint64_t collapsed = 0, guarded = 0;
        double mean_std = 0.0;
    };
    std::vector<Run> runs;
    for (const std::string &name : family_names(gyrf_method_name))
        runs.push_back({family_value(gyrf_method_from_name, name), {}, {}, 0.0, {}, 0, 0, 0.0});
    Progress progress("demo", runs.size() + 1, o.quiet);
    const Model used{model.a, model.q, r_used};
    for (auto &r : runs) {
        Estimator e(r.method, is_particle(r.method) ? used : model, rate, o.particles, o.seed,
                    GYRF_RESAMPLE_SYSTEMATIC, 0.5);
        r.est.resize(n);
        r.sd.resize(n);
        gyrf_state s;
        s.struct_size = sizeof s;
        const auto t0 = std::chrono::steady_clock::now();
        for (std::size_t k = 0; k < n; ++k) {
            gyrf_push_sample(e.g, static_cast<double>(k) / rate, &y[k]);
            gyrf_estimate(e.g, 0, &s);
            r.est[k] = s.drift + mean;
            r.sd[k] = s.drift_std;
            r.mean_std += s.drift_std / static_cast<double>(n);
        }
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        r.collapsed = s.collapsed_steps;
        r.guarded = s.guarded_steps;
        r.allan = allan_of(r.est.data(), r.est.size(), rate);
        progress.advance();
    }
    // 3. Allan analysis of the raw output.
    const AllanOut raw = allan_of(series.values.data(), series.values.size(), rate);
    const double kf_gain = used.r > 0 ? runs[0].sd.back() * runs[0].sd.back() / model.r : 1.0;
    progress.advance();
    progress.finish();

    // 4. Plots.
    std::vector<std::string> written;
    if (!o.no_plots && plots_available()) {
        ::mkdir(o.out.c_str(), 0777);
        if (!exists(o.out))
            throw CommandError{1, "cannot create the plot folder " + o.out};
        write_identify_plot(o.out + "/identify.png", file, {id_plot});
        FilterPlot fp;
        fp.method = "rpf";
        fp.unit = unit;
        fp.title = "RPF (" + std::to_string(o.particles) + " particles) drift estimate, " + series.column;
        const Run &rpf = runs[3];
        // The first 30 s: the whole record is too dense to read.
        const std::size_t shown = std::min<std::size_t>(n, static_cast<std::size_t>(30.0 * rate));
        FilterSeries fs{series.column, {}, {}, {}, {}};
        for (std::size_t k = 0; k < shown; ++k) {
            fs.t.push_back(static_cast<double>(k) / rate);
            fs.y.push_back(series.values[k]);
            fs.estimate.push_back(rpf.est[k]);
            fs.sd.push_back(rpf.sd[k]);
        }
        fp.axes.push_back(fs);
        write_filter_plot(o.out + "/filter.png", fp);
        AllanPlot ap;
        ap.stat = "oadev";
        ap.unit = unit;
        ap.title = "OADEV of " + series.column + ": raw and filtered output";
        auto curve = [&](const std::string &label, const AllanOut &a) {
            AllanCurve c;
            c.label = label;
            c.tau = a.tau;
            c.dev = a.dev;
            c.lo = a.lo;
            c.hi = a.hi;
            c.model = a.model;
            if (a.bi_resolved)
                for (std::size_t i = 0; i < a.tau.size(); ++i)
                    if (a.tau[i] == a.bi_tau) {
                        c.floor_tau = a.tau[i];
                        c.floor_dev = a.dev[i];
                    }
            if (a.n_resolved) {
                c.terms[1] = a.n;
                char buf[96];
                std::snprintf(buf, sizeof buf, "N = %.3g %s", a.n * to_n, n_unit);
                c.term_labels[1] = buf;
            }
            if (a.b_resolved) {
                c.terms[2] = a.b;
                char buf[96];
                std::snprintf(buf, sizeof buf, "B = %.3g %s", a.b * to_b, b_unit);
                c.term_labels[2] = buf;
            }
            return c;
        };
        ap.curves.push_back(curve("raw", raw));
        ap.curves.push_back(curve("kf", runs[0].allan));
        ap.curves.push_back(curve("rpf", runs[3].allan));
        write_allan_plot(o.out + "/allan.png", ap);
        written = {o.out + "/identify.png", o.out + "/filter.png", o.out + "/allan.png"};
    }
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    if (o.json) {
        using nlohmann::json;
        auto terms = [&](const AllanOut &a) {
            auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
            return json{{"N", a.n * to_n}, {"N_sigma", num(a.n_s * to_n)}, {"N_resolved", a.n_resolved},
                        {"N_upper", a.n_resolved ? json(nullptr) : num(a.n_upper * to_n)},
                        {"B", a.b * to_b}, {"B_sigma", num(a.b_s * to_b)}, {"B_resolved", a.b_resolved},
                        {"B_upper", a.b_resolved ? json(nullptr) : num(a.b_upper * to_b)},
                        {"bias_instability", {{"value", num(a.bi * to_b)}, {"tau", num(a.bi_tau)},
                                              {"resolved", a.bi_resolved}}},
                        {"fit", {{"median_rel_error", num(a.median_rel)}, {"worst_ratio", num(a.worst)}}},
                        {"units", {{"N", n_unit}, {"B", b_unit}}}};
        };
        json filters = json::object();
        for (const auto &r : runs)
            filters[gyrf_method_name(r.method)] = {{"ns_per_sample", 1e9 * r.seconds / static_cast<double>(n)},
                                                   {"allan", terms(r.allan)},
                                                   {"mean_std", r.mean_std},
                                                   {"collapsed_steps", r.collapsed},
                                                   {"guarded_steps", r.guarded}};
        json j = {{"file", file}, {"column", series.column}, {"n", n}, {"rate_hz", rate},
                  {"model", {{"order", model.a.size()}, {"coef", model.a}, {"noise_var", model.q},
                             {"measurement_var", model.r}, {"mean", mean},
                             {"ljung_box_p", std::isfinite(id_plot.lb_p) ? json(id_plot.lb_p) : json(nullptr)},
                             {"outliers", h.get(GYRF_AR_OUTLIER_COUNT)}, {"adf_p", h.get(GYRF_AR_ADF_P)}}},
                  {"raw_allan", terms(raw)}, {"filters", filters}, {"kf_gain", kf_gain}, {"plots", written}, {"seconds", total}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    std::printf("gyrf demo: %s, %s x %.8g -> %s, %zu samples at %g Hz (%.1f min)\n", file.c_str(),
                series.column.c_str(), scale, unit.c_str(), n, rate, static_cast<double>(n) / rate / 60.0);
    std::printf("\n1. Drift model (mean removed %.5g %s; %g Hampel outliers flagged; ADF p = %.2g: stationary)\n", mean,
                unit.c_str(), h.get(GYRF_AR_OUTLIER_COUNT), h.get(GYRF_AR_ADF_P));
    std::printf("   AR(%zu) by exact ML with white measurement noise, order by BIC over 1..4, in %.1f s\n",
                model.a.size(), id_seconds);
    std::printf("   coef:");
    for (double c : model.a)
        std::printf(" %.5f", c);
    std::printf("   var(w) = %.4g, var(v) = %.4g (%s)^2, Ljung-Box p = %.3g\n", model.q, model.r, unit.c_str(),
                id_plot.lb_p);
    std::printf("\n2. Filters (%zu particles for PF, RPF, OPF), run over the whole record\n", o.particles);
    // A term the record does not resolve is shown as its bound, never as "0 +- x".
    auto shown = [](double v, double sigma, bool resolved, double upper, double f, bool with_sigma) {
        char buf[64];
        if (!resolved && std::isfinite(upper))
            std::snprintf(buf, sizeof buf, "< %.3g", upper * f);
        else if (with_sigma)
            std::snprintf(buf, sizeof buf, "%.4g +- %.2g", v * f, sigma * f);
        else
            std::snprintf(buf, sizeof buf, "%.4g", v * f);
        return std::string(buf);
    };
    std::printf("   %-4s %12s %16s %16s %12s %10s %10s\n", "", "ns/sample", "N of output", "B of output", "mean std",
                "collapsed", "guarded");
    for (const auto &r : runs) {
        const bool particles = is_particle(r.method);
        std::printf("   %-4s %12.0f %16s %16s %12.4g %10s %10s\n", gyrf_method_name(r.method),
                    1e9 * r.seconds / static_cast<double>(n),
                    shown(r.allan.n, r.allan.n_s, r.allan.n_resolved, r.allan.n_upper, to_n, false).c_str(),
                    shown(r.allan.b, r.allan.b_s, r.allan.b_resolved, r.allan.b_upper, to_b, false).c_str(), r.mean_std,
                    particles ? std::to_string(r.collapsed).c_str() : "-",
                    particles ? std::to_string(r.guarded).c_str() : "-");
    }
    for (const auto &r : runs)
        if (r.collapsed > 0)
            std::printf("   warning: %s: the particle cloud collapsed at %llu of %zu steps (std reported at the floor)\n",
                        gyrf_method_name(r.method), static_cast<unsigned long long>(r.collapsed), n);
    // The KF in steady state: posterior variance P = K var(v), so the gain is P / var(v).
    std::printf("   KF steady-state gain %.3g: each estimate moves %.0f %% of the way to the new sample, so the\n"
                "   filtered output keeps the drift the model puts in z and drops the white part it puts in v\n",
                kf_gain, 100.0 * kf_gain);
    std::printf("\n3. Allan analysis (octave OADEV, IEEE 952 fit) of the raw output\n");
    std::printf("   angle random walk N = %s %s\n", shown(raw.n, raw.n_s, raw.n_resolved, raw.n_upper, to_n, true).c_str(),
                n_unit);
    std::printf("   bias instability  B %s %s%s\n",
                raw.b_resolved ? ("= " + shown(raw.b, raw.b_s, true, NAN, to_b, true)).c_str()
                               : shown(raw.b, raw.b_s, false, raw.b_upper, to_b, true).c_str(),
                b_unit, raw.b_resolved ? "" : " (not resolved by this record)");
    if (raw.bi_resolved)
        std::printf("   bias instability, datasheet (floor / 0.664) = %.4g %s at tau = %.3g s\n", raw.bi * to_b, b_unit,
                    raw.bi_tau);
    else
        std::printf("   bias instability, datasheet (floor / 0.664) < %.4g %s (no floor in this record)\n",
                    raw.bi * to_b, b_unit);
    std::printf("   fitted curve within %.1f %% of the measured one (median), worst %.2fx\n", 100.0 * raw.median_rel,
                raw.worst);
    // What the filters did to N, said from the numbers, not assumed.
    double n_lo = INFINITY, n_hi = 0.0;
    for (const auto &r : runs) {
        n_lo = std::min(n_lo, r.allan.n);
        n_hi = std::max(n_hi, r.allan.n);
    }
    if (raw.n > 0 && n_hi < raw.n)
        std::printf("   the filters' outputs have N at %.3g-%.3g x the raw N: a drift estimate passes on only part of\n"
                    "   the white noise (KF gain %.3g); that is smoothing, not a better gyro: characterise the\n"
                    "   gyro by the raw curve\n",
                    n_lo / raw.n, n_hi / raw.n, kf_gain);
    else if (raw.n > 0)
        std::printf("   the filters' outputs have N at %.3g-%.3g x the raw N: not every filter lowered it\n", n_lo / raw.n,
                    n_hi / raw.n);
    if (!written.empty()) {
        std::printf("\nplots written to %s/: identify.png (residual ACF, roots), filter.png (RPF, first 30 s), "
                    "allan.png (raw, KF, RPF)\n",
                    o.out.c_str());
    } else if (!o.no_plots) {
        std::printf("\n(no plots: this gyrf was built without PLplot)\n");
    }
    std::printf("done in %.1f s\n", total);
    return 0;
}

} // namespace

void add_demo_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<DemoOptions>();
    CLI::App *cmd = app.add_subcommand("demo", "The whole method on the bundled MPU6050 recording (or FILE)");
    cmd->add_option("FILE", o->file, "A recording instead of the bundled one");
    cmd->add_option("--column", o->column, "Axis column (default: gx of the bundled file, else the first numeric)");
    cmd->add_option("--scale", o->scale, "Multiply raw values (default: 1/131 for the bundled MPU6050 counts, else 1)");
    cmd->add_option("--rate", o->rate, "Sample rate in Hz (default: the file's Fs preamble or time stamps)")
        ->check(kPositiveFinite);
    cmd->add_option("--units", o->units, "Unit of the scaled rate: deg/s, rad/s or none (default: deg/s for the bundled file, else none)")
        ->check(CLI::IsMember({"deg/s", "rad/s", "none"}));
    cmd->add_option("--out", o->out, "Folder for the plots (default gyrf-demo)");
    cmd->add_option("--particles", o->particles, "Particles of PF, RPF and OPF (default 200)")->check(CLI::Range(1, 100000));
    add_seed_option(cmd, o->seed);
    cmd->add_flag("--no-plots", o->no_plots, "Do not write plots");
    cmd->add_flag("--json", o->json, "Print one JSON object");
    cmd->add_flag("--quiet", o->quiet, "No progress bar");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_demo(*o); }); });
}

} // namespace gyrf_tool
