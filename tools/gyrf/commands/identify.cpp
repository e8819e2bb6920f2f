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

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace gyrf_tool {

namespace {

struct IdentifyOptions {
    InputOptions in;
    std::string plot;
    std::string method = "yw";
    int order = 0;
    int max_order = 10;
    std::string criterion = "bic";
    std::string detrend = "mean";
    std::string outliers = "flag";
    double outlier_threshold = 5.0;
    int outlier_window = 50;
    int ljung_box_lags = 0;
    bool json = false, quiet = false;
};


// Indices the outlier screen flagged, of the last identification.
std::vector<size_t> outlier_indices(const ArHandle &ar)
{
    size_t count = 0;
    gyrf_ar_outlier_indices(ar.h, nullptr, 0, &count);
    std::vector<size_t> v(count);
    gyrf_ar_outlier_indices(ar.h, v.data(), v.size(), &count);
    return v;
}

std::string fmt(const char *f, double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string join(const std::vector<double> &v, const char *f)
{
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i)
        s += (i ? ", " : "") + fmt(f, v[i]);
    return s;
}

// Identifies one axis: prints the summary (text mode) and returns the JSON object.
nlohmann::json identify_axis(const IdentifyOptions &o, const Series &series, double rate, double scale,
                             IdentifyPlot *plot)
{
    if (o.order > 0 && series.values.size() < static_cast<std::size_t>(std::max(10, 3 * (o.order + 1))))
        throw CommandError{2, o.in.file + ": " + std::to_string(series.values.size()) + " samples are too few for AR(" +
                                  std::to_string(o.order) + ") (at least " +
                                  std::to_string(std::max(10, 3 * (o.order + 1))) + " needed)"};

    ArHandle ar;
    ar.set(GYRF_AR_PARAM_METHOD, family_value(gyrf_ar_method_from_name, o.method));
    ar.set(GYRF_AR_PARAM_ORDER, o.order);
    ar.set(GYRF_AR_PARAM_MAX_ORDER, o.max_order);
    ar.set(GYRF_AR_PARAM_CRITERION, family_value(gyrf_criterion_from_name, o.criterion));
    ar.set(GYRF_AR_PARAM_DETREND, family_value(gyrf_detrend_from_name, o.detrend));
    ar.set(GYRF_AR_PARAM_OUTLIERS, family_value(gyrf_outlier_mode_from_name, o.outliers));
    ar.set(GYRF_AR_PARAM_OUTLIER_THRESHOLD, o.outlier_threshold);
    ar.set(GYRF_AR_PARAM_OUTLIER_WINDOW, o.outlier_window);
    ar.set(GYRF_AR_PARAM_LJUNG_BOX_LAGS, o.ljung_box_lags);
    // One line on what is being done, terminal or not (ML of a long record
    // can take minutes; a log file otherwise shows nothing).
    if (!o.quiet)
        std::cerr << "gyrf: identifying AR(" << (o.order > 0 ? std::to_string(o.order) : "1.." + std::to_string(o.max_order))
                  << ") by " << gyrf_ar_method_description(family_value(gyrf_ar_method_from_name, o.method)) << " on " << series.values.size() << " samples of "
                  << series.column << "\n";
    const gyrf_status st = gyrf_ar_identify(ar.h, series.values.data(), series.values.size(), rate);
    if (st != GYRF_OK) {
        const std::string detail = with_source_line(gyrf_ar_last_error(ar.h), "at sample ", series);
        throw CommandError{exit_status_of(st), o.in.file + ": " + status_message(st, detail)};
    }

    const int p = static_cast<int>(ar.get(GYRF_AR_ORDER));
    const std::vector<double> coef = ar.array(GYRF_AR_COEF);
    const std::vector<double> coef_se = ar.array(GYRF_AR_COEF_SE);
    const std::vector<double> roots_mod = ar.array(GYRF_AR_ROOTS_MODULUS);
    const std::vector<size_t> outliers = outlier_indices(ar);
    const double var_w = ar.get(GYRF_AR_NOISE_VAR);
    const double var_v = ar.get(GYRF_AR_MEASUREMENT_VAR);
    const bool stationary = ar.get(GYRF_AR_STATIONARY) == 1.0;
    // What a user must not miss: the order search stopped at its limit, or the
    // residuals are not white (the model leaves structure in the data).
    const bool at_limit = o.order == 0 && p == o.max_order;
    const double lb_p = ar.get(GYRF_AR_LJUNG_BOX_P);
    const bool residuals_white = !(lb_p < 0.05);
    if (!o.quiet && at_limit)
        std::cerr << "gyrf: warning: " << series.column << ": the order search stopped at its limit, AR(" << p
                  << "); the data may want a higher order (--max-order) or another model\n";
    if (!o.quiet && !residuals_white)
        std::cerr << "gyrf: warning: " << series.column << ": the AR(" << p << ") residuals fail the Ljung-Box test (p = "
                  << lb_p << " < 0.05): the model leaves correlation in the data\n";
    const std::string var_unit = o.in.units == "none" ? "(input unit)^2" : "(" + o.in.units + ")^2";
    std::vector<double> A(static_cast<std::size_t>(p * p)), Q(A.size()), C(static_cast<std::size_t>(p));
    gyrf_ar_state_space(coef.data(), static_cast<size_t>(p), var_w, A.data(), Q.data(), C.data());

    if (plot) {
        plot->column = series.column;
        plot->residuals = ar.array(GYRF_AR_RESIDUALS);
        plot->roots_real = ar.array(GYRF_AR_ROOTS_REAL);
        plot->roots_imag = ar.array(GYRF_AR_ROOTS_IMAG);
        plot->lb_lags = static_cast<int>(ar.get(GYRF_AR_LJUNG_BOX_LAGS));
        plot->lb_p = ar.get(GYRF_AR_LJUNG_BOX_P);
        plot->order = p;
    }
    using nlohmann::json;
    json j;
    {
        auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
        j["file"] = o.in.file;
        j["column"] = series.column;
        j["scale"] = scale;
        j["n"] = series.values.size();
        j["rate_hz"] = rate;
        j["mean"] = ar.get(GYRF_AR_MEAN);
        j["trend_slope"] = ar.get(GYRF_AR_TREND_SLOPE);
        j["detrend"] = o.detrend;
        j["method"] = o.method;
        j["criterion"] = o.order > 0 ? json(nullptr) : json(o.criterion);
        j["order"] = p;
        j["order_at_limit"] = at_limit;
        j["residuals_white"] = residuals_white;
        j["var_unit"] = var_unit;
        j["coef"] = coef;
        json se = json::array();
        for (double v : coef_se)
            se.push_back(num(v));
        j["coef_se"] = se;
        j["noise_var"] = var_w;
        j["noise_var_se"] = num(ar.get(GYRF_AR_NOISE_VAR_SE));
        j["measurement_var"] = var_v;
        j["measurement_var_se"] = num(ar.get(GYRF_AR_MEASUREMENT_VAR_SE));
        j["loglik"] = ar.get(GYRF_AR_LOGLIK);
        j["aic"] = ar.get(GYRF_AR_AIC);
        j["bic"] = ar.get(GYRF_AR_BIC);
        json by_order = json::array();
        for (double v : ar.array(GYRF_AR_CRITERION_BY_ORDER))
            by_order.push_back(num(v));
        j["criterion_by_order"] = by_order;
        j["ljung_box"] = {{"lags", static_cast<int>(ar.get(GYRF_AR_LJUNG_BOX_LAGS))},
                          {"q", num(ar.get(GYRF_AR_LJUNG_BOX_Q))},
                          {"p", num(ar.get(GYRF_AR_LJUNG_BOX_P))}};
        j["adf"] = {{"stat", num(ar.get(GYRF_AR_ADF_STAT))},
                    {"p", num(ar.get(GYRF_AR_ADF_P))},
                    {"lags", static_cast<int>(ar.get(GYRF_AR_ADF_LAGS))},
                    {"regression", "c"}};
        j["jarque_bera"] = {{"stat", num(ar.get(GYRF_AR_JB_STAT))}, {"p", num(ar.get(GYRF_AR_JB_P))}};
        j["residual_jarque_bera"] = {{"stat", num(ar.get(GYRF_AR_RESID_JB_STAT))},
                                     {"p", num(ar.get(GYRF_AR_RESID_JB_P))}};
        j["outliers"] = {{"mode", o.outliers}, {"count", outliers.size()}, {"indices", outliers}};
        j["roots_modulus"] = roots_mod;
        j["stationary"] = stationary;
        j["state_space"] = {{"A", A}, {"Q", Q}, {"C", C}, {"R", var_v}, {"layout", "row-major"}};
    }
    if (o.json)
        return j;

    const double adf_p = ar.get(GYRF_AR_ADF_P);
    std::cout << "gyrf identify: " << o.in.file << ", " << series.column << " (scale " << fmt("%.8g", scale) << "), "
              << series.values.size() << " samples at " << fmt("%g", rate) << " Hz ("
              << fmt("%.1f", static_cast<double>(series.values.size()) / rate) << " s)\n";
    std::cout << "pre-treatment\n";
    if (o.detrend == "linear")
        std::cout << "  linear trend removed: mean " << fmt("%.6g", ar.get(GYRF_AR_MEAN)) << ", slope "
                  << fmt("%.6g", ar.get(GYRF_AR_TREND_SLOPE)) << " per s\n";
    else if (o.detrend == "mean")
        std::cout << "  mean removed: " << fmt("%.6g", ar.get(GYRF_AR_MEAN)) << "\n";
    else
        std::cout << "  no detrending\n";
    if (o.outliers == "off")
        std::cout << "  outliers: not checked\n";
    else {
        std::cout << "  outliers (Hampel, " << fmt("%g", o.outlier_threshold) << " robust sd, window +/-"
                  << o.outlier_window << "): " << outliers.size()
                  << (o.outliers == "replace" ? " replaced by the window median" : " flagged, data unchanged");
        for (std::size_t i = 0; i < outliers.size() && i < 8; ++i)
            std::cout << (i ? ", " : "; at " + series.row_name + " ") << series.lines[outliers[i]];
        std::cout << (outliers.size() > 8 ? ", ..." : "") << "\n";
    }
    std::cout << "  stationarity: ADF tau = " << fmt("%.3f", ar.get(GYRF_AR_ADF_STAT)) << " ("
              << static_cast<int>(ar.get(GYRF_AR_ADF_LAGS)) << " lags), p = " << fmt("%.4g", adf_p)
              << (adf_p < 0.05 ? "  -> unit root rejected (stationary)" : "  -> unit root NOT rejected") << "\n";
    std::cout << "  normality: Jarque-Bera = " << fmt("%.4g", ar.get(GYRF_AR_JB_STAT))
              << ", p = " << fmt("%.4g", ar.get(GYRF_AR_JB_P)) << "\n";
    std::cout << "model: AR(" << p << ") by " << gyrf_ar_method_description(family_value(gyrf_ar_method_from_name, o.method));
    if (o.order > 0)
        std::cout << ", order fixed\n";
    else
        std::cout << ", order by " << (o.criterion == "aic" ? "AIC" : "BIC") << " over 1.." << o.max_order << "\n";
    std::cout << "  z_k = ";
    for (int i = 0; i < p; ++i)
        std::cout << (i ? (coef[static_cast<std::size_t>(i)] < 0 ? " - " : " + ") : (coef[0] < 0 ? "-" : ""))
                  << fmt("%.6f", std::abs(coef[static_cast<std::size_t>(i)])) << " z_{k-" << i + 1 << "}";
    std::cout << " + w_k\n";
    std::cout << "  standard errors: " << join(coef_se, "%.2g") << "\n";
    std::cout << "  var(w) = " << fmt("%.6g", var_w) << " " << var_unit << ",  var(v) = " << fmt("%.6g", var_v) << " "
              << var_unit << (o.method == "ml" ? "" : " (not estimated: use --method ml)") << "\n";
    if (at_limit)
        std::cout << "  warning: the order search stopped at its limit (--max-order " << o.max_order << ")\n";
    std::cout << "  lnL = " << fmt("%.3f", ar.get(GYRF_AR_LOGLIK)) << ", AIC = " << fmt("%.3f", ar.get(GYRF_AR_AIC))
              << ", BIC = " << fmt("%.3f", ar.get(GYRF_AR_BIC)) << "\n";
    std::cout << "diagnostics\n";
    std::cout << "  Ljung-Box Q(" << static_cast<int>(ar.get(GYRF_AR_LJUNG_BOX_LAGS))
              << ") = " << fmt("%.3f", ar.get(GYRF_AR_LJUNG_BOX_Q)) << ", p = " << fmt("%.4g", ar.get(GYRF_AR_LJUNG_BOX_P))
              << (residuals_white ? "  -> residuals white" : "  -> residuals NOT white (warning)") << "\n";
    std::cout << "  residual Jarque-Bera = " << fmt("%.4g", ar.get(GYRF_AR_RESID_JB_STAT))
              << ", p = " << fmt("%.4g", ar.get(GYRF_AR_RESID_JB_P)) << "\n";
    std::cout << "  characteristic roots |z|: " << join(roots_mod, "%.4f") << " -> "
              << (stationary ? "stationary" : "NOT stationary") << "\n";
    std::cout << "state space (x_k = " << (p == 1 ? std::string("z_k") : p == 2 ? std::string("[z_k, z_{k-1}]") : "[z_k .. z_{k-" + std::to_string(p - 1) + "}]")
              << ", y_k = z_k + v_k)\n  A = [";
    for (int i = 0; i < p; ++i) {
        std::cout << (i ? "       " : "") << "[";
        for (int k = 0; k < p; ++k)
            std::cout << (k ? ", " : "") << fmt("%.6g", A[static_cast<std::size_t>(i * p + k)]);
        std::cout << "]" << (i + 1 < p ? "\n" : "]\n");
    }
    std::cout << "  Q[0][0] = var(w), C = [1 0 ...], R = var(v)\n";
    return j;
}

int run_identify(const IdentifyOptions &o)
{
    check_plot_target(o.plot);
    const double scale = parse_scale(o.in.scale);
    std::unique_ptr<BusyIndicator> busy(new BusyIndicator("identify: reading " + o.in.file, o.quiet));
    const Recording rec = read_input(o.in, scale);
    busy.reset();
    const double rate = resolve_rate(o.in.rate, rec);
    report_gaps(rec, true);
    std::vector<IdentifyPlot> plots(rec.axes.size());
    nlohmann::json all = nlohmann::json::array();
    for (std::size_t i = 0; i < rec.axes.size(); ++i) {
        if (!o.json && rec.axes.size() > 1)
            std::cout << (i ? "\n" : "") << "== axis " << rec.axes[i].column << " ==\n";
        BusyIndicator axis_busy("identify: " + rec.axes[i].column, o.quiet);
        all.push_back(identify_axis(o, rec.axes[i], rate, scale, o.plot.empty() ? nullptr : &plots[i]));
    }
    if (o.json)
        std::cout << (rec.axes.size() == 1 ? with_stamps(all[0], rec)
                                           : nlohmann::json{{"file", o.in.file}, {"stamps", stamp_json(rec)}, {"axes", all}}).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    if (!o.plot.empty())
        write_identify_plot(o.plot, o.in.file, plots);
    return 0;
}

} // namespace

void add_identify_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<IdentifyOptions>();
    CLI::App *cmd = app.add_subcommand("identify", "Identify the AR drift model of one recorded gyro axis");
    add_input_options(cmd, o->in, "gaps reported", "for var(w) and var(v)");
    cmd->add_option("--plot", o->plot, "Write residual ACF + characteristic roots to FILE.png|.svg|.pdf");
    add_choice_option(cmd, "--method", o->method, gyrf_ar_method_name, "Estimator: ");
    auto *order = cmd->add_option("--order", o->order, "Fixed AR order, 1..64")->check(CLI::Range(1, 64));
    cmd->add_option("--max-order", o->max_order, "Largest order tried when selecting, 1..64 (default 10)")
        ->check(CLI::Range(1, 64))
        ->excludes(order);
    add_choice_option(cmd, "--criterion", o->criterion, gyrf_criterion_name, "Order selection: ")->excludes(order);
    add_choice_option(cmd, "--detrend", o->detrend, gyrf_detrend_name);
    add_choice_option(cmd, "--outliers", o->outliers, gyrf_outlier_mode_name);
    cmd->add_option("--outlier-threshold", o->outlier_threshold, "Hampel threshold in robust sd (default 5)")
        ->check(CLI::Range(1.0, 1e6));
    cmd->add_option("--outlier-window", o->outlier_window, "Hampel half-window in samples, 0 = whole series (default 50)")
        ->check(CLI::Range(0, 10000000));
    cmd->add_option("--lb-lags", o->ljung_box_lags, "Ljung-Box lags (default: max(min(10, n/5), p+1))")
        ->check(CLI::Range(0, 1000000));
    cmd->add_flag("--json", o->json, "Print one JSON object instead of the summary");
    cmd->add_flag("--quiet", o->quiet, "No progress indicator on stderr");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_identify(*o); }); });
}

} // namespace gyrf_tool
