// `gyrf paper`: the method paper's experiment end to end on a simulated AR(2)
// drift, its Tables 1 and 2 next to our numbers (with KF, UKF and OPF rows the
// paper does not have). The paper's printed values are quoted from its
// Tables 1 and 2 (Gao & Xie, "Application of RPF in MEMS gyro random drift
// filtering"; summarised with those tables in docs/method.md).
#include "commands.hpp"

#include "choices.hpp"
#include "common.hpp"
#include "handles.hpp"
#include "monte_carlo.hpp"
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
#include <thread>
#include <vector>

namespace gyrf_tool {

namespace {

// Paper, Table 1 (RMSE) and Table 2 (Q, N, B "as printed"): PAPER.md.
const std::size_t kPaperParticles[3] = {50, 100, 200};
const double kPaperRmse[2][3] = {{1.05280, 0.90772, 0.66667}, {1.03591, 0.72980, 0.35690}};
struct PaperRow {
    const char *series;
    double q, n, b;
};
const PaperRow kPaperTable2[] = {{"raw", 0.92541, 0.00314, 0.02985},   {"pf/50", 0.36520, 0.00251, 0.02067},
                                 {"pf/100", 0.34295, 0.00252, 0.01982}, {"pf/200", 0.32967, 0.00250, 0.02153},
                                 {"rpf/50", 0.32110, 0.00247, 0.01995}, {"rpf/100", 0.31984, 0.00246, 0.01999},
                                 {"rpf/200", 0.30145, 0.00248, 0.02016}, {"ukf", 0.32160, 0.00361, 0.01893}};

struct PaperOptions {
    std::size_t runs = 100, n = 5000;
    double q = 45.0, r = 0.3, rate = 10.0;
    std::uint64_t seed = 1;
    bool json = false, quiet = false;
};

struct Case {
    gyrf_method method;
    std::size_t particles; // 0 for KF and UKF
    std::string name() const
    {
        return std::string(gyrf_method_name(method)) + (particles ? "/" + std::to_string(particles) : "");
    }
};

// Q, N, B of a rate series by the library's noise-term fit (octave OADEV).
struct Terms {
    double q = 0.0, n = 0.0, b = 0.0;
};

Terms allan_terms(const std::vector<double> &x, double rate)
{
    AllanHandle a;
    if (gyrf_allan_compute(a.h, x.data(), x.size(), rate) != GYRF_OK)
        throw CommandError{1, std::string("Allan analysis failed: ") + gyrf_allan_last_error(a.h)};
    Terms t;
    double sigma = 0.0;
    gyrf_allan_noise(a.h, GYRF_NOISE_FIT, GYRF_NOISE_Q, &t.q, &sigma);
    gyrf_allan_noise(a.h, GYRF_NOISE_FIT, GYRF_NOISE_N, &t.n, &sigma);
    gyrf_allan_noise(a.h, GYRF_NOISE_FIT, GYRF_NOISE_B, &t.b, &sigma);
    return t;
}

int run_paper(const PaperOptions &o)
{
    if (o.runs < 1 || o.n < 16)
        throw CommandError{2, "--runs must be >= 1 and --n >= 16"};
    const Model model{{0.5235, -0.2411}, o.q, o.r}; // the paper's eq. 11
    std::vector<Case> cases;
    for (gyrf_method m : particle_methods(false))
        cases.push_back({m, 0});
    for (gyrf_method m : particle_methods(true))
        for (std::size_t p : kPaperParticles)
            cases.push_back({m, p});
    const std::size_t nc = cases.size();
    std::vector<double> sse(o.runs * nc, 0.0);
    std::vector<Terms> raw_terms(o.runs), out_terms(o.runs * nc);
    Progress progress("paper", o.runs, o.quiet);
    const auto t0 = std::chrono::steady_clock::now();
    const unsigned threads = run_monte_carlo(o.runs, progress, std::to_string(o.n) + " samples per run (--n)",
                                             [&](std::size_t run, RunScratch &s) {
        s.est.resize(o.n);
        simulate(model, o.n, o.seed * 1000003ull + run, s.z, s.y);
        raw_terms[run] = allan_terms(s.y, o.rate);
        for (std::size_t c = 0; c < nc; ++c) {
            // The paper's PF and RPF are the textbook ones: no collapse guard.
            Estimator e(cases[c].method, model, o.rate, cases[c].particles, o.seed * 7919ull + run * 131ull + c + 1,
                        GYRF_RESAMPLE_SYSTEMATIC, 0.5, false);
            e.push_block(s.y, s.est);
            double sum = 0.0;
            for (std::size_t k = 0; k < o.n; ++k)
                sum += (s.est[k] - s.z[k]) * (s.est[k] - s.z[k]);
            sse[run * nc + c] = sum;
            out_terms[run * nc + c] = allan_terms(s.est, o.rate);
        }
    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Averages in run order (deterministic whatever the thread schedule).
    auto mean_terms = [&](auto get) {
        Terms m;
        for (std::size_t run = 0; run < o.runs; ++run) {
            const Terms t = get(run);
            m.q += t.q / static_cast<double>(o.runs);
            m.n += t.n / static_cast<double>(o.runs);
            m.b += t.b / static_cast<double>(o.runs);
        }
        return m;
    };
    const Terms raw = mean_terms([&](std::size_t run) { return raw_terms[run]; });
    std::vector<double> rmse(nc);
    std::vector<Terms> filtered(nc);
    for (std::size_t c = 0; c < nc; ++c) {
        double s = 0.0;
        for (std::size_t run = 0; run < o.runs; ++run)
            s += sse[run * nc + c];
        rmse[c] = std::sqrt(s / (static_cast<double>(o.runs) * static_cast<double>(o.n)));
        filtered[c] = mean_terms([&](std::size_t run) { return out_terms[run * nc + c]; });
    }
    auto paper_row = [](const std::string &name) -> const PaperRow * {
        for (const auto &r : kPaperTable2)
            if (name == r.series)
                return &r;
        return nullptr;
    };

    if (o.json) {
        using nlohmann::json;
        json t1 = json::object(), t2 = json::array();
        for (std::size_t c = 0; c < nc; ++c) {
            const std::string m = gyrf_method_name(cases[c].method);
            if (cases[c].particles)
                t1[m][std::to_string(cases[c].particles)] = rmse[c];
            else
                t1[m] = rmse[c];
        }
        json paper1 = json::object();
        for (int m = 0; m < 2; ++m)
            for (int i = 0; i < 3; ++i)
                paper1[m == 0 ? "pf" : "rpf"][std::to_string(kPaperParticles[i])] = kPaperRmse[m][i];
        auto row = [&](const std::string &name, const Terms &t) {
            auto ratio = [](double v, double ref) { return ref > 0.0 ? json(v / ref) : json(nullptr); };
            json r = {{"series", name}, {"Q", t.q}, {"N", t.n}, {"B", t.b},
                      {"Q_ratio", ratio(t.q, raw.q)}, {"N_ratio", ratio(t.n, raw.n)}, {"B_ratio", ratio(t.b, raw.b)}};
            if (const PaperRow *p = paper_row(name))
                r["paper"] = {{"Q", p->q}, {"N", p->n}, {"B", p->b}, {"Q_ratio", p->q / kPaperTable2[0].q},
                              {"N_ratio", p->n / kPaperTable2[0].n}, {"B_ratio", p->b / kPaperTable2[0].b}};
            else
                r["paper"] = nullptr;
            return r;
        };
        t2.push_back(row("raw", raw));
        for (std::size_t c = 0; c < nc; ++c)
            t2.push_back(row(cases[c].name(), filtered[c]));
        json j;
        j["settings"] = {{"ar", model.a}, {"q", o.q}, {"r", o.r}, {"n", o.n}, {"runs", o.runs}, {"rate_hz", o.rate},
                         {"seed", o.seed}, {"resampler", "systematic"}, {"ess_threshold", 0.5},
                         {"allan", "octave OADEV, IEEE 952 GLS fit"}, {"threads", threads}};
        j["table1"] = {{"rmse", t1}, {"paper", paper1}};
        j["table2"] = {{"rows", t2},
                       {"units", {{"Q", "u*s"}, {"N", "u*sqrt(s)"}, {"B", "u"}, {"u", "unit of the simulated drift"}}},
                       {"paper_units", "as printed: Q, N in .h^1/2, B in .h^-1 (not convertible: the paper states no unit)"}};
        j["seconds"] = seconds;
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    std::printf("gyrf paper: AR(2) z_k = 0.5235 z_{k-1} - 0.2411 z_{k-2} + w_k, y_k = z_k + v_k, var(w) = %g, "
                "var(v) = %g,\n  %zu runs x %zu samples at %g Hz (a fresh truth and measurement per run), "
                "%.1f s on %u threads\n\n",
                o.q, o.r, o.runs, o.n, o.rate, seconds, threads);
    std::printf("Table 1: RMSE of the drift estimate (paper eq. 14)\n");
    std::printf("  %-12s %10s %10s %10s\n", "", "N = 50", "N = 100", "N = 200");
    for (gyrf_method m : particle_methods(true)) {
        std::printf("  %-12s", (std::string("ours, ") + gyrf_method_name(m)).c_str());
        for (std::size_t c = 0; c < nc; ++c)
            if (cases[c].method == m)
                std::printf(" %10.5f", rmse[c]);
        std::printf("\n");
        if (m == GYRF_METHOD_PF || m == GYRF_METHOD_RPF) { // the two the paper ran
            std::printf("  %-12s", (std::string("paper, ") + gyrf_method_name(m)).c_str());
            for (int i = 0; i < 3; ++i)
                std::printf(" %10.5f", kPaperRmse[m == GYRF_METHOD_PF ? 0 : 1][i]);
            std::printf("\n");
        }
    }
    std::printf("  %-12s %10.5f   (exact Kalman filter: the bound no filter beats)\n", "ours, kf", rmse[0]);
    std::printf("  %-12s %10.5f\n\n", "ours, ukf", rmse[1]);
    std::printf("Table 2: Allan noise terms (octave OADEV, IEEE 952 fit), averaged over the runs;\n"
                "  ours in u*s, u*sqrt(s), u (u: the drift's unit); the paper's as printed; ratio = to the raw series\n");
    std::printf("  %-9s %11s %11s %11s   %8s %8s %8s | %8s %8s %8s   %6s %6s %6s\n", "series", "Q", "N", "B", "Q/raw",
                "N/raw", "B/raw", "paper Q", "N", "B", "Q/raw", "N/raw", "B/raw");
    auto ratio = [](double v, double ref) {
        char buf[32];
        if (ref > 0.0)
            std::snprintf(buf, sizeof buf, "%8.3f", v / ref);
        else
            std::snprintf(buf, sizeof buf, "%8s", "-");
        return std::string(buf);
    };
    auto print_row = [&](const std::string &name, const Terms &t) {
        std::printf("  %-9s %11.5g %11.5g %11.5g   %s %s %s", name.c_str(), t.q, t.n, t.b, ratio(t.q, raw.q).c_str(),
                    ratio(t.n, raw.n).c_str(), ratio(t.b, raw.b).c_str());
        if (const PaperRow *p = paper_row(name))
            std::printf(" | %8.5f %8.5f %8.5f   %6.3f %6.3f %6.3f\n", p->q, p->n, p->b, p->q / kPaperTable2[0].q,
                        p->n / kPaperTable2[0].n, p->b / kPaperTable2[0].b);
        else
            std::printf(" |\n");
    };
    print_row("raw", raw);
    for (std::size_t c = 0; c < nc; ++c)
        print_row(cases[c].name(), filtered[c]);
    return 0;
}

} // namespace

void add_paper_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<PaperOptions>();
    CLI::App *cmd = app.add_subcommand("paper", "The method paper's experiment: its Tables 1 and 2 beside ours");
    cmd->add_option("--runs", o->runs, "Monte Carlo runs (default 100)")->check(CLI::Range(1, 100000));
    cmd->add_option("--n", o->n, "samples per run (default 5000, the paper's)")->check(CLI::Range(16, 100000000));
    cmd->add_option("--q", o->q, "var(w) (default 45: reproduces the paper's PF column; the paper states none)")
        ->check(kPositiveFinite);
    cmd->add_option("--r", o->r, "var(v) (default 0.3)")->check(kPositiveFinite);
    add_seed_option(cmd, o->seed);
    cmd->add_flag("--json", o->json, "Print one JSON object");
    cmd->add_flag("--quiet", o->quiet, "No progress bar");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_paper(*o); }); });
}

} // namespace gyrf_tool
