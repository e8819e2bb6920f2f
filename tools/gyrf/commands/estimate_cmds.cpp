#include "stamp_json.hpp"
#include "commands.hpp"

#include "choices.hpp"
#include "common.hpp"
#include "handles.hpp"
#include "monte_carlo.hpp"
#include "input.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "sim.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <array>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace gyrf_tool {

namespace {

// ---------------------------------------------------------------- simulate
// The simulated model and run of simulate and mc (the method paper's AR(2)
// by default; var(w), var(v) defaults differ per subcommand).
struct SimulationOptions {
    std::string ar = "0.5235,-0.2411";
    double q, r, rate = 10.0;
    std::size_t n = 5000;
    std::uint64_t seed = 1;
};

void add_simulation_options(CLI::App *cmd, SimulationOptions &o, const std::string &n_what)
{
    cmd->add_option("--ar", o.ar, "AR coefficients a1,a2,... (default the paper's 0.5235,-0.2411)");
    cmd->add_option("--q", o.q, "var(w), process noise variance (default " + shortest(o.q) + ")");
    cmd->add_option("--r", o.r, "var(v), measurement noise variance (default " + shortest(o.r) + ")");
    cmd->add_option("--n", o.n, n_what + ", 1..1e9 (default 5000)")->check(CLI::Range(std::size_t{1}, std::size_t{1000000000}));
    cmd->add_option("--rate", o.rate, "sample rate in Hz (default 10)")->check(kPositiveFinite);
    add_seed_option(cmd, o.seed);
}

struct SimulateOptions {
    SimulationOptions sim{"0.5235,-0.2411", 1.0, 1.0};
};

int run_simulate(const SimulateOptions &o)
{
    Model m{parse_list(o.sim.ar, "--ar"), o.sim.q, o.sim.r};
    check_model(m, o.sim.rate);
    std::vector<double> z, y;
    simulate(m, o.sim.n, o.sim.seed, z, y);
    std::printf("t,truth,measurement\n");
    for (std::size_t k = 0; k < o.sim.n; ++k) {
        const std::string row = shortest(static_cast<double>(k) / o.sim.rate) + "," + shortest(z[k]) + "," + shortest(y[k]) + "\n";
        std::fputs(row.c_str(), stdout);
    }
    return 0;
}

// ---------------------------------------------------------------- filter
struct FilterOptions {
    InputOptions in;
    std::string method = "rpf", ar, resampler = "systematic", detrend = "mean", plot;
    std::string model_from = "ar"; // ar: AR(p) by ML (or --ar); allan: gyrf_model_from_noise on the Allan terms
    double q = 0.0, r = -1.0, ess = 0.5;
    std::size_t particles = 200;
    std::size_t identify_samples = kIdentifySamples;
    std::uint64_t seed = 1;
    bool json = false, quiet = false, no_guard = false;
};

} // namespace

void report_collapse(const std::string &label, gyrf_method method, const gyrf_state &s)
{
    if (!is_particle(method) || s.struct_size < offsetof(gyrf_state, guarded_steps) + sizeof s.guarded_steps)
        return;
    const bool has_predicted = s.struct_size >= offsetof(gyrf_state, prior_resets) + sizeof s.prior_resets;
    // Steps the filter ran: the samples and the prediction-only steps of gaps
    // (a gap past the model's horizon is one restart from the prior instead).
    const std::uint64_t steps = s.samples + (has_predicted ? s.predicted_steps : s.gap_steps);
    if (s.collapsed_steps > 0)
        std::cerr << "gyrf: warning: " << label << ": " << gyrf_method_name(method) << ": the particle cloud collapsed at "
                  << s.collapsed_steps << " of " << steps
                  << " steps (narrower than any posterior of the model: std reported at that floor)";
    else
        std::cerr << "gyrf: " << label << ": " << gyrf_method_name(method) << ": no collapse in " << steps << " steps";
    if (has_predicted && s.prior_resets > 0)
        std::cerr << "; " << s.prior_resets << (s.prior_resets == 1 ? " gap" : " gaps")
                  << " longer than the model's memory restarted from its stationary prior";
    if (s.guarded_steps > 0)
        std::cerr << "; " << s.guarded_steps << " steps drawn from the locally optimal proposal (var_v < var_w: the "
                  << "likelihood is sharper than the prior)";
    std::cerr << "\n";
}

Model identify_filter_model(const std::string &file, const std::vector<double> &y, double rate, bool particles,
                            bool quiet, std::size_t max_samples)
{
    // The model from the data: exact ML of AR(p) + white noise, order by BIC
    // up to 4, on the first max_samples samples (0: all).
    ArHandle ar;
    ar.set(GYRF_AR_PARAM_METHOD, GYRF_AR_MAX_LIKELIHOOD);
    ar.set(GYRF_AR_PARAM_MAX_ORDER, 4);
    ar.set(GYRF_AR_PARAM_DETREND, GYRF_DETREND_NONE);
    const std::size_t n = max_samples > 0 ? std::min(max_samples, y.size()) : y.size();
    if (!quiet) {
        if (n < y.size())
            std::cerr << "gyrf: identifying AR(1..4) by exact ML on the first " << n << " of " << y.size()
                      << " samples (--identify-samples; 0 = all)\n";
        else
            std::cerr << "gyrf: identifying AR(1..4) by exact ML on " << n << " samples\n";
    }
    const gyrf_status st = gyrf_ar_identify(ar.h, y.data(), n, rate);
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), file + ": identification failed: " + gyrf_ar_last_error(ar.h)};
    Model m;
    m.a = ar.array(GYRF_AR_COEF);
    m.q = ar.get(GYRF_AR_NOISE_VAR);
    m.r = ar.get(GYRF_AR_MEASUREMENT_VAR);
    if (!(m.r > 0.0) && particles) {
        m.r = 1e-6 * m.q; // ML put no variance in v: a tiny floor keeps the likelihood defined
        if (!quiet)
            std::cerr << "gyrf: ML put no variance in v; particle filters use var(v) = 1e-6 var(w)\n";
    }
    return m;
}

namespace {

// The random-walk + Gauss-Markov model of one axis from its Allan analysis
// (OADEV, octave taus, the weighted IEEE 952 fit): N and Q as fitted, B with
// the tau of the floor when the curve has one, K as fitted when resolved, else
// its upper bound (a filter told the bias never wanders would lock onto its
// first estimate).
struct AllanModel {
    gyrf_noise_model model{};
    std::array<double, 5> terms{};
    double floor_tau = NAN;
    bool k_resolved = false;
};

AllanModel allan_filter_model(const std::string &file, const Series &series, const std::vector<double> &y, double rate)
{
    AllanHandle a;
    a.set(GYRF_ALLAN_PARAM_STAT, GYRF_ALLAN_OADEV);
    a.set(GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_OCTAVE);
    const gyrf_status st = gyrf_allan_compute(a.h, y.data(), y.size(), rate);
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), file + ": " + series.column + ": Allan analysis for --model-from allan: " +
                                                   status_message(st, gyrf_allan_last_error(a.h))};
    AllanModel m;
    for (int k = 0; k < 4; ++k) {
        double v = 0.0, sd = 0.0, upper = NAN;
        int resolved = 0;
        if (gyrf_allan_noise(a.h, GYRF_NOISE_FIT, static_cast<gyrf_noise_term>(k), &v, &sd) != GYRF_OK)
            v = 0.0;
        gyrf_allan_noise_bound(a.h, static_cast<gyrf_noise_term>(k), &resolved, &upper);
        if (k == GYRF_NOISE_K) {
            m.k_resolved = resolved != 0;
            if (!resolved && std::isfinite(upper))
                v = upper;
        }
        m.terms[static_cast<std::size_t>(k)] = std::isfinite(v) && v > 0.0 ? v : 0.0;
    }
    if (a.fit(GYRF_FIT_BIAS_INSTABILITY_RESOLVED) == 1.0)
        m.floor_tau = a.fit(GYRF_FIT_BIAS_INSTABILITY_TAU);
    m.model.struct_size = sizeof m.model;
    const gyrf_status ms = gyrf_model_from_noise(m.terms.data(), m.floor_tau, NAN, rate, &m.model);
    if (ms != GYRF_OK)
        throw CommandError{exit_status_of(ms), file + ": " + series.column +
                                                   ": no filter model from the Allan terms: " + gyrf_strerror(ms)};
    return m;
}

struct FilteredAxis {
    std::string column;
    Model model;
    std::optional<AllanModel> allan;
    double mean = 0.0;
    std::vector<double> t, y, estimate, sd;
    std::uint64_t collapsed = 0, guarded = 0;
};

int run_filter(const FilterOptions &o)
{
    check_plot_target(o.plot);
    std::unique_ptr<BusyIndicator> busy(new BusyIndicator("filter: reading " + o.in.file, o.quiet));
    const Recording rec = read_input(o.in, parse_scale(o.in.scale));
    busy.reset();
    const double rate = resolve_rate(o.in.rate, rec);
    report_gaps(rec, false);
    const gyrf_method method = method_of(o.method);
    if (o.model_from == "allan" && !o.ar.empty())
        throw CommandError{2, "--model-from allan and --ar exclude each other (the model comes from the Allan terms)"};
    if (!o.ar.empty() && (!(o.q > 0.0) || !(o.r >= 0.0)))
        throw CommandError{2, "--ar needs --q > 0 and --r >= 0"};
    const std::size_t n = rec.axes.front().values.size();
    std::vector<FilteredAxis> out(rec.axes.size());
    std::vector<std::pair<std::string, gyrf_state>> pending_reports; // printed after the progress bar
    Progress progress("filter", n * rec.axes.size(), o.quiet);
    for (std::size_t ai = 0; ai < rec.axes.size(); ++ai) {
        const Series &series = rec.axes[ai];
        FilteredAxis &fa = out[ai];
        fa.column = series.column;
        std::vector<double> y = series.values;
        if (o.detrend == "mean") {
            for (double v : y)
                fa.mean += v;
            fa.mean /= static_cast<double>(y.size());
            for (double &v : y)
                v -= fa.mean;
        }
        if (o.model_from == "allan") {
            fa.allan = allan_filter_model(o.in.file, series, y, rate);
            if (!o.quiet) {
                const gyrf_noise_model &nm = fa.allan->model;
                std::cerr << "gyrf: " << series.column << ": model from the Allan terms: white var(v) = " << nm.var_v
                          << ", random walk var = " << nm.rw_var << " per sample"
                          << (fa.allan->k_resolved ? "" : " (K unresolved: its upper bound)") << ", Gauss-Markov ";
                if (nm.gm_sigma > 0.0)
                    std::cerr << "sd " << nm.gm_sigma << " with T = " << nm.gm_tau_s << " s\n";
                else
                    std::cerr << "none (no Allan floor in this record)\n";
            }
        } else if (!o.ar.empty()) {
            fa.model = Model{parse_list(o.ar, "--ar"), o.q, o.r};
        } else {
            fa.model = identify_filter_model(o.in.file, y, rate, is_particle(method), o.quiet, o.identify_samples);
            if (!o.quiet)
                std::cerr << "gyrf: " << series.column << ": model by ML: AR(" << fa.model.a.size()
                          << ") var(w) = " << fa.model.q << ", var(v) = " << fa.model.r << "\n";
        }
        const int resampler = family_value(gyrf_resampler_from_name, o.resampler);
        std::unique_ptr<Estimator> est_owner =
            fa.allan ? std::make_unique<Estimator>(method, fa.allan->model, rate, o.particles, o.seed, resampler, o.ess, !o.no_guard)
                     : std::make_unique<Estimator>(method, fa.model, rate, o.particles, o.seed, resampler, o.ess, !o.no_guard);
        Estimator &est = *est_owner;
        gyrf_state s;
        s.struct_size = sizeof s;
        fa.t.resize(n);
        fa.y = series.values;
        fa.estimate.resize(n);
        fa.sd.resize(n);
        std::size_t next_gap = 0;
        std::uint64_t missing_before = 0;
        for (std::size_t k = 0; k < n; ++k) {
            // With time stamps the sample goes in at its place on the fitted
            // grid (a burst of host stamps is no gap); a gap runs
            // prediction-only steps (the C API counts them).
            while (next_gap < rec.gap_rows.size() && rec.gap_rows[next_gap].first <= k)
                missing_before += rec.gap_rows[next_gap++].second;
            const double grid_t = static_cast<double>(k + missing_before) / rate;
            const double t = rec.time_s.empty() ? grid_t : rec.time_s[k];
            const gyrf_status st = gyrf_push_sample(est.g, grid_t, &y[k]);
            if (st != GYRF_OK)
                throw CommandError{exit_status_of(st), o.in.file + ":" + (series.row_name == "line" ? "" : " " + series.row_name + " ") +
                                                           std::to_string(series.lines[k]) + ": " +
                                                           gyrf_last_error(est.g)};
            gyrf_estimate(est.g, 0, &s);
            fa.t[k] = t;
            fa.estimate[k] = s.drift + fa.mean;
            fa.sd[k] = s.drift_std;
            if ((k & 1023) == 1023)
                progress.advance(1024);
        }
        fa.collapsed = s.collapsed_steps;
        fa.guarded = s.guarded_steps;
        pending_reports.push_back({series.column, s});
    }
    progress.finish();
    for (const auto &r : pending_reports)
        report_collapse(r.first, method, r.second);
    const bool multi = out.size() > 1;
    if (o.json) {
        nlohmann::json axes = nlohmann::json::array();
        for (const auto &fa : out)
            axes.push_back({{"column", fa.column},
                            {"model", fa.allan ? nlohmann::json{{"from", "allan"},
                                                                {"terms", {{"Q", fa.allan->terms[0]}, {"N", fa.allan->terms[1]},
                                                                           {"B", fa.allan->terms[2]}, {"K", fa.allan->terms[3]}}},
                                                                {"k_resolved", fa.allan->k_resolved},
                                                                {"floor_tau", std::isfinite(fa.allan->floor_tau) ? nlohmann::json(fa.allan->floor_tau) : nlohmann::json(nullptr)},
                                                                {"var_v", fa.allan->model.var_v},
                                                                {"rw_var", fa.allan->model.rw_var},
                                                                {"gm_sigma", fa.allan->model.gm_sigma},
                                                                {"gm_tau_s", fa.allan->model.gm_tau_s}}
                                               : nlohmann::json{{"from", "ar"}, {"ar", fa.model.a}, {"q", fa.model.q}, {"r", fa.model.r}}},
                            {"mean_removed", fa.mean},
                            {"t", fa.t},
                            {"measurement", fa.y},
                            {"estimate", fa.estimate},
                            {"std", fa.sd},
                            {"collapsed_steps", is_particle(method) ? nlohmann::json(fa.collapsed) : nlohmann::json(nullptr)},
                            {"guarded_steps", is_particle(method) ? nlohmann::json(fa.guarded) : nlohmann::json(nullptr)}});
        nlohmann::json j = {{"file", o.in.file}, {"method", o.method}, {"rate_hz", rate}, {"n", n},
                            {"particles", is_particle(method) ? nlohmann::json(o.particles) : nlohmann::json(nullptr)},
                            {"seed", o.seed}, {"collapse_guard", !o.no_guard}, {"gaps", rec.gaps}, {"missing_samples", rec.missing_samples},
                            {"stamps", stamp_json(rec)}, {"axes", axes}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    } else {
        std::printf("t");
        for (const auto &fa : out) {
            if (multi)
                std::printf(",%s_measurement,%s_estimate,%s_std", fa.column.c_str(), fa.column.c_str(), fa.column.c_str());
            else
                std::printf(",measurement,estimate,std");
        }
        std::printf("\n");
        // Shortest round-trip numbers: a 1e6-row output is not 66 MB per axis.
        std::string row;
        for (std::size_t k = 0; k < n; ++k) {
            row = shortest(out[0].t[k]);
            for (const auto &fa : out)
                row += "," + shortest(fa.y[k]) + "," + shortest(fa.estimate[k]) + "," + shortest(fa.sd[k]);
            row += "\n";
            std::fputs(row.c_str(), stdout);
        }
    }
    if (!o.plot.empty()) {
        FilterPlot plot;
        plot.method = o.method;
        plot.unit = o.in.units == "none" ? "input unit" : o.in.units;
        plot.title = o.method + " estimate of " + o.in.file.substr(o.in.file.find_last_of('/') + 1);
        for (const auto &fa : out)
            plot.axes.push_back({fa.column, fa.t, fa.y, fa.estimate, fa.sd});
        write_filter_plot(o.plot, plot);
    }
    return 0;
}

// ---------------------------------------------------------------- mc
struct McOptions {
    SimulationOptions sim{"0.5235,-0.2411", 45.0, 0.3};
    std::string particles = "50,100,200", methods = all_methods();
    std::size_t runs = 100;
    bool same_data = false, json = false, quiet = false, no_guard = false;
};

int run_mc(const McOptions &o)
{
    const Model m{parse_list(o.sim.ar, "--ar"), o.sim.q, o.sim.r};
    std::vector<std::size_t> counts;
    for (double v : parse_list(o.particles, "--particles")) {
        if (v < 1 || v > 1e15 || v != std::floor(v))
            throw CommandError{2, "--particles: integers 1..1e15"};
        counts.push_back(static_cast<std::size_t>(v));
    }
    std::vector<gyrf_method> methods;
    {
        std::stringstream ss(o.methods);
        std::string item;
        while (std::getline(ss, item, ','))
            methods.push_back(method_of(item));
    }
    if (o.runs < 1 || o.sim.n < 1)
        throw CommandError{2, "--runs and --n must be >= 1"};
    check_model(m, o.sim.rate);
    // Cases: (method, particles); KF and UKF once.
    struct Case {
        gyrf_method method;
        std::size_t particles;
    };
    std::vector<Case> cases;
    for (gyrf_method mt : methods) {
        if (!is_particle(mt))
            cases.push_back({mt, 0});
        else
            for (std::size_t c : counts)
                cases.push_back({mt, c});
    }
    { // validate the model once, on this thread, for a clear error
        Estimator probe(GYRF_METHOD_KF, m, o.sim.rate, 1, 1, 0, 0.5);
    }
    std::vector<double> sse(o.runs * cases.size(), 0.0), secs(o.runs * cases.size(), 0.0);
    Progress progress("mc", o.runs, o.quiet);
    run_monte_carlo(o.runs, progress, std::to_string(o.sim.n) + " samples per run (--n)", [&](std::size_t run, RunScratch &s) {
        s.est.resize(o.sim.n);
        simulate(m, o.sim.n, o.same_data ? o.sim.seed : o.sim.seed * 1000003ull + run, s.z, s.y);
        for (std::size_t c = 0; c < cases.size(); ++c) {
            Estimator e(cases[c].method, m, o.sim.rate, cases[c].particles, o.sim.seed * 7919ull + run * 131ull + c + 1,
                        GYRF_RESAMPLE_SYSTEMATIC, 0.5, !o.no_guard);
            const auto t0 = std::chrono::steady_clock::now();
            e.push_block(s.y, s.est);
            secs[run * cases.size() + c] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            double sum = 0.0;
            for (std::size_t k = 0; k < o.sim.n; ++k)
                sum += (s.est[k] - s.z[k]) * (s.est[k] - s.z[k]);
            sse[run * cases.size() + c] = sum;
        }
    });
    // RMSE over runs and time (the method paper's eq. 14), summed in run order: deterministic.
    nlohmann::json rmse, seconds;
    std::vector<std::string> lines;
    for (std::size_t c = 0; c < cases.size(); ++c) {
        double s = 0.0, t = 0.0;
        for (std::size_t run = 0; run < o.runs; ++run) {
            s += sse[run * cases.size() + c];
            t += secs[run * cases.size() + c];
        }
        const double value = std::sqrt(s / (static_cast<double>(o.runs) * static_cast<double>(o.sim.n)));
        const std::string name = gyrf_method_name(cases[c].method);
        if (cases[c].particles == 0) {
            rmse[name] = value;
            seconds[name] = t;
        } else {
            rmse[name][std::to_string(cases[c].particles)] = value;
            seconds[name][std::to_string(cases[c].particles)] = t;
        }
        char buf[128];
        std::snprintf(buf, sizeof buf, "%-4s %8s  %.5f  (%.2f s)", name.c_str(),
                      cases[c].particles ? ("N=" + std::to_string(cases[c].particles)).c_str() : "", value, t);
        lines.push_back(buf);
    }
    if (o.json) {
        nlohmann::json j;
        j["rmse"] = rmse;
        j["seconds"] = seconds;
        j["settings"] = {{"ar", m.a}, {"q", o.sim.q}, {"r", o.sim.r}, {"n", o.sim.n}, {"runs", o.runs}, {"rate_hz", o.sim.rate},
                         {"seed", o.sim.seed}, {"same_data", o.same_data}, {"particles", counts},
                         {"resampler", "systematic"}, {"ess_threshold", 0.5}, {"collapse_guard", !o.no_guard}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    } else {
        std::printf("RMSE over %zu runs x %zu samples (eq. 14), var(w) = %g, var(v) = %g\n", o.runs, o.sim.n, o.sim.q, o.sim.r);
        for (const auto &l : lines)
            std::printf("  %s\n", l.c_str());
    }
    return 0;
}

} // namespace

void add_simulate_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<SimulateOptions>();
    CLI::App *cmd = app.add_subcommand("simulate", "Simulate an AR drift observed in white noise (CSV t,truth,measurement)");
    add_simulation_options(cmd, o->sim, "samples");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_simulate(*o); }); });
}

void add_filter_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<FilterOptions>();
    CLI::App *cmd = app.add_subcommand("filter", "Estimate the drift of a recording (CSV t,measurement,estimate,std)");
    add_input_options(cmd, o->in, "gaps filled by prediction steps", "for the plot");
    add_choice_option(cmd, "--method", o->method, gyrf_method_name);
    cmd->add_option("--model-from", o->model_from,
                    "ar (default: AR(p) by exact ML, or --ar) or allan (random walk from K + Gauss-Markov from the "
                    "Allan floor, white noise from N: gyrf_model_from_noise)")
        ->check(CLI::IsMember({"ar", "allan"}));
    cmd->add_option("--ar", o->ar, "AR coefficients a1,a2,... (default: identified from FILE by ML)");
    cmd->add_option("--q", o->q, "var(w) with --ar");
    cmd->add_option("--r", o->r, "var(v) with --ar");
    cmd->add_option("--identify-samples", o->identify_samples,
                    "Identify the model on the first N samples (default 1048576; 0 = all); the filter runs on all")
        ->check(CLI::Range(std::size_t{0}, std::numeric_limits<std::size_t>::max()))
        ->excludes("--ar");
    cmd->add_option("--particles", o->particles, "particles (default 200)")->check(CLI::Range(1, 10000000));
    add_seed_option(cmd, o->seed);
    add_choice_option(cmd, "--resampler", o->resampler, gyrf_resampler_name);
    cmd->add_option("--ess-threshold", o->ess, "resample when ESS < F N (default 0.5; 1 = every step)")
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--detrend", o->detrend, "mean (default: removed, added back to the estimate) or none")
        ->check(CLI::IsMember({"mean", "none"}));
    cmd->add_option("--plot", o->plot, "Write measurement, estimate and +-2 sigma band to FILE.png|.svg|.pdf");
    cmd->add_flag("--json", o->json, "Print one JSON object (per axis: t, measurement, estimate, std) instead of CSV");
    cmd->add_flag("--quiet", o->quiet, "No progress bar or model message on stderr");
    cmd->add_flag("--no-collapse-guard", o->no_guard,
                  "PF/RPF: the textbook SIR proposal even when the likelihood is sharper than the prior");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_filter(*o); }); });
}

void add_mc_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<McOptions>();
    CLI::App *cmd = app.add_subcommand("mc", "Monte Carlo RMSE of the estimators (the method paper's Table 1)");
    add_simulation_options(cmd, o->sim, "samples per run");
    cmd->add_option("--runs", o->runs, "Monte Carlo runs (default 100)");
    cmd->add_option("--particles", o->particles, "particle counts (default 50,100,200)");
    cmd->add_option("--methods", o->methods, "methods, comma-separated (default " + all_methods() + ")");
    cmd->add_flag("--same-data", o->same_data, "one truth/measurement sequence for every run (filters reseeded)");
    cmd->add_flag("--no-collapse-guard", o->no_guard,
                  "PF/RPF: the textbook SIR proposal even when the likelihood is sharper than the prior (the paper's PF)");
    cmd->add_flag("--json", o->json, "Print one JSON object");
    cmd->add_flag("--quiet", o->quiet, "No progress bar");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_mc(*o); }); });
}

} // namespace gyrf_tool
