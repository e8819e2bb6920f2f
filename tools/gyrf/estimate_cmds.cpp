#include "estimate_cmds.hpp"

#include "common.hpp"
#include "input.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace gyrf_tool {

namespace {

// The tool's own Gaussian source for simulated data (splitmix64 + Box-Muller):
// the same seed gives the same series on every platform.
class Noise {
public:
    explicit Noise(std::uint64_t seed) : s_(seed) {}
    double uniform()
    {
        std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
    }
    double gauss() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(6.283185307179586 * uniform()); }

private:
    std::uint64_t s_;
};

std::vector<double> parse_list(const std::string &text, const char *option)
{
    std::vector<double> v;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        char *end = nullptr;
        const double x = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !std::isfinite(x))
            throw CommandError{2, std::string(option) + ": not a number: \"" + item + "\""};
        v.push_back(x);
    }
    if (v.empty())
        throw CommandError{2, std::string(option) + ": empty list"};
    return v;
}

struct Model {
    std::vector<double> a;
    double q = 1.0, r = 1.0;
};

// Truth z and measurement y of the AR model plus white noise; a burn-in of
// 2000 steps brings a stationary model to its stationary distribution.
void simulate(const Model &m, std::size_t n, std::uint64_t seed, std::vector<double> &z, std::vector<double> &y)
{
    Noise noise(seed);
    const std::size_t p = m.a.size();
    std::vector<double> hist(p, 0.0);
    const double sw = std::sqrt(m.q), sv = std::sqrt(m.r);
    z.resize(n);
    y.resize(n);
    for (std::size_t k = 0; k < n + 2000; ++k) {
        double zn = sw * noise.gauss();
        for (std::size_t i = 0; i < p; ++i)
            zn += m.a[i] * hist[i];
        for (std::size_t i = p - 1; i >= 1; --i)
            hist[i] = hist[i - 1];
        hist[0] = zn;
        if (k >= 2000) {
            z[k - 2000] = zn;
            y[k - 2000] = zn + sv * noise.gauss();
        }
    }
}

gyrf_method method_of(const std::string &name)
{
    gyrf_method m;
    if (gyrf_method_from_name(name.c_str(), &m) != GYRF_OK)
        throw CommandError{2, "unknown method \"" + name + "\" (kf, ukf, pf, rpf, opf)"};
    return m;
}

struct Estimator {
    gyrf_estimator *g = nullptr;
    Estimator(gyrf_method method, const Model &m, double rate, std::size_t particles, std::uint64_t seed,
              int resampler, double ess)
    {
        const gyrf_status st = gyrf_create(&g, method, 1, m.a.data(), m.a.size(), &m.q, &m.r, rate, 0);
        if (st != GYRF_OK)
            throw CommandError{exit_status_of(st), std::string("cannot create the estimator: ") + gyrf_strerror(st) +
                                                       " (check --ar: a stationary model, --q > 0, --r > 0)"};
        if (method >= GYRF_METHOD_PF) {
            set(GYRF_PARAM_PARTICLES, static_cast<double>(particles));
            set(GYRF_PARAM_SEED, static_cast<double>(seed % 9007199254740993ull));
            set(GYRF_PARAM_RESAMPLER, resampler);
            set(GYRF_PARAM_ESS_THRESHOLD, ess);
        }
    }
    ~Estimator() { gyrf_destroy(g); }
    Estimator(const Estimator &) = delete;
    Estimator &operator=(const Estimator &) = delete;
    void set(gyrf_param k, double v)
    {
        const gyrf_status st = gyrf_set_param(g, k, v);
        if (st != GYRF_OK)
            throw CommandError{exit_status_of(st), gyrf_last_error(g)};
    }
};

const std::map<std::string, int> kResamplers = {
    {"systematic", GYRF_RESAMPLE_SYSTEMATIC}, {"stratified", GYRF_RESAMPLE_STRATIFIED},
    {"multinomial", GYRF_RESAMPLE_MULTINOMIAL}, {"residual", GYRF_RESAMPLE_RESIDUAL}};

// ---------------------------------------------------------------- simulate
struct SimulateOptions {
    std::string ar = "0.5235,-0.2411";
    double q = 1.0, r = 1.0, rate = 10.0;
    std::size_t n = 5000;
    std::uint64_t seed = 1;
};

int run_simulate(const SimulateOptions &o)
{
    Model m{parse_list(o.ar, "--ar"), o.q, o.r};
    if (!(o.q > 0.0) || o.r < 0.0)
        throw CommandError{2, "--q must be > 0 and --r >= 0"};
    std::vector<double> z, y;
    simulate(m, o.n, o.seed, z, y);
    std::printf("t,truth,measurement\n");
    for (std::size_t k = 0; k < o.n; ++k)
        std::printf("%.10g,%.17g,%.17g\n", static_cast<double>(k) / o.rate, z[k], y[k]);
    return 0;
}

// ---------------------------------------------------------------- filter
struct FilterOptions {
    std::string file, method = "rpf", ar, column, scale = "1", resampler = "systematic", detrend = "mean";
    double rate = 0.0, q = 0.0, r = -1.0, ess = 0.5;
    std::size_t particles = 200;
    std::uint64_t seed = 1;
};

int run_filter(const FilterOptions &o)
{
    const Series series = read_series(o.file, o.column, parse_scale(o.scale));
    const double rate = resolve_rate(o.rate, series);
    const gyrf_method method = method_of(o.method);
    std::vector<double> y = series.values;
    double mean = 0.0;
    if (o.detrend == "mean") {
        for (double v : y)
            mean += v;
        mean /= static_cast<double>(y.size());
        for (double &v : y)
            v -= mean;
    }
    Model m;
    if (!o.ar.empty()) {
        if (!(o.q > 0.0) || !(o.r >= 0.0))
            throw CommandError{2, "--ar needs --q > 0 and --r >= 0"};
        m = Model{parse_list(o.ar, "--ar"), o.q, o.r};
    } else {
        // The model from the data: exact ML of AR(p) + white noise, order by BIC.
        gyrf_ar *ar = nullptr;
        if (gyrf_ar_create(&ar) != GYRF_OK)
            throw CommandError{1, "out of memory"};
        gyrf_ar_set_param(ar, GYRF_AR_PARAM_METHOD, GYRF_AR_MAX_LIKELIHOOD);
        gyrf_ar_set_param(ar, GYRF_AR_PARAM_MAX_ORDER, 4);
        gyrf_ar_set_param(ar, GYRF_AR_PARAM_DETREND, GYRF_DETREND_NONE);
        const gyrf_status st = gyrf_ar_identify(ar, y.data(), y.size(), rate);
        if (st != GYRF_OK) {
            const std::string msg = gyrf_ar_last_error(ar);
            gyrf_ar_destroy(ar);
            throw CommandError{exit_status_of(st), o.file + ": identification failed: " + msg};
        }
        size_t p = 0;
        gyrf_ar_get_array(ar, GYRF_AR_COEF, nullptr, 0, &p);
        m.a.resize(p);
        gyrf_ar_get_array(ar, GYRF_AR_COEF, m.a.data(), p, &p);
        gyrf_ar_get(ar, GYRF_AR_NOISE_VAR, &m.q);
        gyrf_ar_get(ar, GYRF_AR_MEASUREMENT_VAR, &m.r);
        gyrf_ar_destroy(ar);
        if (!(m.r > 0.0) && method >= GYRF_METHOD_PF)
            m.r = 1e-6 * m.q; // ML put no variance in v: a tiny floor keeps the likelihood defined
        std::cerr << "gyrf: model by ML: AR(" << p << ") var(w) = " << m.q << ", var(v) = " << m.r << "\n";
    }
    Estimator est(method, m, rate, o.particles, o.seed, kResamplers.at(o.resampler), o.ess);
    std::printf("t,measurement,estimate,std\n");
    gyrf_state s;
    s.struct_size = sizeof s;
    for (std::size_t k = 0; k < y.size(); ++k) {
        const double t = static_cast<double>(k) / rate;
        const gyrf_status st = gyrf_push_sample(est.g, t, &y[k]);
        if (st != GYRF_OK)
            throw CommandError{exit_status_of(st), o.file + ":" + std::to_string(series.lines[k]) + ": " +
                                                       gyrf_last_error(est.g)};
        gyrf_estimate(est.g, 0, &s);
        std::printf("%.10g,%.17g,%.17g,%.17g\n", t, series.values[k], s.drift + mean, s.drift_std);
    }
    return 0;
}

// ---------------------------------------------------------------- mc
struct McOptions {
    std::string ar = "0.5235,-0.2411", particles = "50,100,200", methods = "kf,ukf,pf,rpf,opf";
    double q = 45.0, r = 0.3, rate = 10.0;
    std::size_t n = 5000, runs = 100;
    std::uint64_t seed = 1;
    bool same_data = false, json = false, quiet = false;
};

int run_mc(const McOptions &o)
{
    const Model m{parse_list(o.ar, "--ar"), o.q, o.r};
    std::vector<std::size_t> counts;
    for (double v : parse_list(o.particles, "--particles")) {
        if (v < 1 || v != std::floor(v))
            throw CommandError{2, "--particles: positive integers"};
        counts.push_back(static_cast<std::size_t>(v));
    }
    std::vector<gyrf_method> methods;
    {
        std::stringstream ss(o.methods);
        std::string item;
        while (std::getline(ss, item, ','))
            methods.push_back(method_of(item));
    }
    if (o.runs < 1 || o.n < 1)
        throw CommandError{2, "--runs and --n must be >= 1"};
    // Cases: (method, particles); KF and UKF once.
    struct Case {
        gyrf_method method;
        std::size_t particles;
    };
    std::vector<Case> cases;
    for (gyrf_method mt : methods) {
        if (mt < GYRF_METHOD_PF)
            cases.push_back({mt, 0});
        else
            for (std::size_t c : counts)
                cases.push_back({mt, c});
    }
    { // validate the model once, on this thread, for a clear error
        Estimator probe(GYRF_METHOD_KF, m, o.rate, 1, 1, 0, 0.5);
    }
    std::vector<double> sse(o.runs * cases.size(), 0.0), secs(o.runs * cases.size(), 0.0);
    std::atomic<std::size_t> next{0}, done{0};
    std::mutex err_mutex;
    std::string error;
    const bool progress = !o.quiet && isatty(STDERR_FILENO);
    auto worker = [&] {
        std::vector<double> z, y, est(o.n);
        for (;;) {
            const std::size_t run = next++;
            if (run >= o.runs)
                return;
            try {
                simulate(m, o.n, o.same_data ? o.seed : o.seed * 1000003ull + run, z, y);
                for (std::size_t c = 0; c < cases.size(); ++c) {
                    Estimator e(cases[c].method, m, o.rate, cases[c].particles,
                                o.seed * 7919ull + run * 131ull + c + 1, GYRF_RESAMPLE_SYSTEMATIC, 0.5);
                    const auto t0 = std::chrono::steady_clock::now();
                    gyrf_push_block(e.g, y.data(), o.n, est.data());
                    secs[run * cases.size() + c] =
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                    double s = 0.0;
                    for (std::size_t k = 0; k < o.n; ++k)
                        s += (est[k] - z[k]) * (est[k] - z[k]);
                    sse[run * cases.size() + c] = s;
                }
            } catch (const CommandError &e) {
                std::lock_guard<std::mutex> lock(err_mutex);
                error = e.message;
                return;
            }
            const std::size_t d = ++done;
            if (progress) {
                std::lock_guard<std::mutex> lock(err_mutex);
                std::fprintf(stderr, "\r[%-40s] %zu/%zu runs", std::string(40 * d / o.runs, '#').c_str(), d, o.runs);
                if (d == o.runs)
                    std::fprintf(stderr, "\n");
            }
        }
    };
    const unsigned threads = std::max(1u, std::min<unsigned>(std::thread::hardware_concurrency(), static_cast<unsigned>(o.runs)));
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t)
        pool.emplace_back(worker);
    for (auto &t : pool)
        t.join();
    if (!error.empty())
        throw CommandError{1, error};
    // RMSE over runs and time (the method paper's eq. 14), summed in run order: deterministic.
    nlohmann::json rmse, seconds;
    std::vector<std::string> lines;
    for (std::size_t c = 0; c < cases.size(); ++c) {
        double s = 0.0, t = 0.0;
        for (std::size_t run = 0; run < o.runs; ++run) {
            s += sse[run * cases.size() + c];
            t += secs[run * cases.size() + c];
        }
        const double value = std::sqrt(s / (static_cast<double>(o.runs) * static_cast<double>(o.n)));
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
        j["settings"] = {{"ar", m.a}, {"q", o.q}, {"r", o.r}, {"n", o.n}, {"runs", o.runs}, {"rate_hz", o.rate},
                         {"seed", o.seed}, {"same_data", o.same_data}, {"particles", counts},
                         {"resampler", "systematic"}, {"ess_threshold", 0.5}};
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("RMSE over %zu runs x %zu samples (eq. 14), var(w) = %g, var(v) = %g\n", o.runs, o.n, o.q, o.r);
        for (const auto &l : lines)
            std::printf("  %s\n", l.c_str());
    }
    return 0;
}

} // namespace

void add_estimator_commands(CLI::App &app, int *exit_status)
{
    {
        auto o = std::make_shared<SimulateOptions>();
        CLI::App *cmd = app.add_subcommand("simulate", "Simulate an AR drift observed in white noise (CSV t,truth,measurement)");
        cmd->add_option("--ar", o->ar, "AR coefficients a1,a2,... (default the paper's 0.5235,-0.2411)");
        cmd->add_option("--q", o->q, "var(w), process noise variance (default 1)");
        cmd->add_option("--r", o->r, "var(v), measurement noise variance (default 1)");
        cmd->add_option("--n", o->n, "samples (default 5000)");
        cmd->add_option("--rate", o->rate, "sample rate in Hz (default 10)")->check(CLI::PositiveNumber);
        cmd->add_option("--seed", o->seed, "random seed (default 1)");
        cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_simulate(*o); }); });
    }
    {
        auto o = std::make_shared<FilterOptions>();
        CLI::App *cmd = app.add_subcommand("filter", "Estimate the drift of a recording (CSV t,measurement,estimate,std)");
        cmd->add_option("FILE", o->file, "Recording (formats as identify), - for stdin")->required();
        cmd->add_option("--rate", o->rate, "Sample rate in Hz (default: the file's Fs preamble)")->check(CLI::PositiveNumber);
        cmd->add_option("--method", o->method, "kf, ukf, pf, rpf (default) or opf")
            ->check(CLI::IsMember({"kf", "ukf", "pf", "rpf", "opf"}));
        cmd->add_option("--ar", o->ar, "AR coefficients a1,a2,... (default: identified from FILE by ML)");
        cmd->add_option("--q", o->q, "var(w) with --ar");
        cmd->add_option("--r", o->r, "var(v) with --ar");
        cmd->add_option("--particles", o->particles, "particles (default 200)")->check(CLI::Range(1, 10000000));
        cmd->add_option("--seed", o->seed, "random seed (default 1)");
        cmd->add_option("--resampler", o->resampler, "systematic (default), stratified, multinomial, residual")
            ->check(CLI::IsMember({"systematic", "stratified", "multinomial", "residual"}));
        cmd->add_option("--ess-threshold", o->ess, "resample when ESS < F N (default 0.5; 1 = every step)")
            ->check(CLI::Range(0.0, 1.0));
        cmd->add_option("--detrend", o->detrend, "mean (default: removed, added back to the estimate) or none")
            ->check(CLI::IsMember({"mean", "none"}));
        cmd->add_option("--column", o->column, "Column by 0-based index or header name");
        cmd->add_option("--scale", o->scale, "Multiply raw values, e.g. 1/131");
        cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_filter(*o); }); });
    }
    {
        auto o = std::make_shared<McOptions>();
        CLI::App *cmd = app.add_subcommand("mc", "Monte Carlo RMSE of the estimators (the method paper's Table 1)");
        cmd->add_option("--ar", o->ar, "AR coefficients (default 0.5235,-0.2411)");
        cmd->add_option("--q", o->q, "var(w) (default 45)");
        cmd->add_option("--r", o->r, "var(v) (default 0.3)");
        cmd->add_option("--n", o->n, "samples per run (default 5000)");
        cmd->add_option("--runs", o->runs, "Monte Carlo runs (default 100)");
        cmd->add_option("--particles", o->particles, "particle counts (default 50,100,200)");
        cmd->add_option("--methods", o->methods, "methods (default kf,ukf,pf,rpf,opf)");
        cmd->add_option("--rate", o->rate, "sample rate in Hz (default 10)")->check(CLI::PositiveNumber);
        cmd->add_option("--seed", o->seed, "random seed (default 1)");
        cmd->add_flag("--same-data", o->same_data, "one truth/measurement sequence for every run (filters reseeded)");
        cmd->add_flag("--json", o->json, "Print one JSON object");
        cmd->add_flag("--quiet", o->quiet, "No progress bar");
        cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_mc(*o); }); });
    }
}

} // namespace gyrf_tool
