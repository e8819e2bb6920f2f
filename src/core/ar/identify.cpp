#include "ar/identify.hpp"

#include "ar/diagnostics.hpp"
#include "ar/estimators.hpp"
#include "ar/pretreat.hpp"
#include "util/error.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace gyrf::core {

namespace {

double penalty(Criterion c, double k, double m)
{
    return c == Criterion::aic ? 2.0 * k : k * std::log(m);
}

ArFit fit_order(ArMethod method, const double *x, std::size_t n, std::size_t p)
{
    switch (method) {
    case ArMethod::yule_walker: return yule_walker(x, n, p);
    case ArMethod::burg: return burg(x, n, p);
    case ArMethod::least_squares: return least_squares(x, n, p);
    case ArMethod::max_likelihood: return max_likelihood(x, n, p);
    }
    fail(ErrorKind::invalid_argument, "unknown AR method");
}

} // namespace

Identification identify(const double *x, std::size_t n, double rate_hz, const IdentifySettings &s)
{
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
        fail(ErrorKind::invalid_argument, "rate_hz must be finite and > 0, got " + std::to_string(rate_hz));
    const std::size_t pmax = s.order > 0 ? s.order : s.max_order;
    if (pmax < 1 || pmax > 64)
        fail(ErrorKind::invalid_argument, "AR order must be in 1..64, got " + std::to_string(pmax));
    require_finite(x, n);
    const std::size_t need = std::max<std::size_t>(10, 3 * (pmax + 1));
    if (n < need)
        fail(ErrorKind::not_enough_data, "AR order " + std::to_string(pmax) + " needs at least " +
                                             std::to_string(need) + " samples, got " + std::to_string(n));

    Identification id;
    id.n = n;
    id.rate_hz = rate_hz;
    id.method = s.method;
    std::vector<double> y(x, x + n);

    // 1. Outliers (on the raw series: the Hampel window follows slow drift).
    if (s.outliers != 0) {
        const OutlierScan scan = hampel_outliers(y, s.outlier_window, s.outlier_threshold);
        id.outliers = scan.indices;
        if (s.outliers == 3 && !scan.indices.empty())
            fail(ErrorKind::bad_data, std::to_string(scan.indices.size()) + " outlier(s) found, first at sample " +
                                          std::to_string(scan.indices.front()) + " (value " +
                                          std::to_string(x[scan.indices.front()]) + ")");
        if (s.outliers == 2)
            for (std::size_t i = 0; i < scan.indices.size(); ++i)
                y[scan.indices[i]] = scan.medians[i];
    }

    // 2. Detrending.
    const Detrended dt = detrend(y, s.detrend, rate_hz);
    id.mean = dt.mean;
    id.trend_slope = dt.slope;
    double var = 0.0;
    for (double v : y)
        var += v * v;
    if (!(var > 0.0))
        fail(ErrorKind::bad_data, "series is constant after pre-treatment");

    // 3. Stationarity and normality of the pre-treated series.
    const AdfResult adf = adf_test(y.data(), n);
    id.adf_stat = adf.stat;
    id.adf_p = adf.p;
    id.adf_lags = adf.lags;
    const JarqueBera jb = jarque_bera(y.data(), n);
    id.jb_stat = jb.stat;
    id.jb_p = jb.p;

    // 4. Order selection and fit.
    ArFit fit;
    if (s.order > 0) {
        fit = fit_order(s.method, y.data(), n, s.order);
        id.criterion_by_order.push_back(-2.0 * fit.loglik + penalty(s.criterion, fit.free_parameters, fit.nobs));
    } else {
        id.criterion_by_order.assign(pmax, std::numeric_limits<double>::quiet_NaN());
        const double dn = static_cast<double>(n);
        std::vector<double> vars;
        double m = dn;
        switch (s.method) {
        case ArMethod::yule_walker: vars = yule_walker_variances(y.data(), n, pmax); break;
        case ArMethod::burg: vars = burg_variances(y.data(), n, pmax); break;
        case ArMethod::least_squares: {
            vars = least_squares_rss_common(y.data(), n, pmax);
            m = static_cast<double>(n - pmax);
            for (double &v : vars)
                v /= m;
            break;
        }
        case ArMethod::max_likelihood: break;
        }
        std::size_t best = 0;
        // ML: each order's optimum starts (among others) from the order
        // below's; standard errors and residuals only for the chosen order.
        MlOptimum best_opt, lower;
        MlStartData start_data;
        bool have_lower = false;
        for (std::size_t p = 1; p <= pmax; ++p) {
            double crit;
            if (s.method == ArMethod::max_likelihood) {
                // An order whose likelihood surface has no usable optimum (e.g.
                // high orders on white data drive var_w to 0 and the stationary
                // covariance singular) is left out of the selection (NaN in
                // criterion_by_order) instead of failing the whole identification.
                MlOptimum opt;
                try {
                    opt = max_likelihood_optimum(y.data(), n, p, have_lower ? &lower : nullptr, true, &start_data);
                } catch (const Error &e) {
                    if (e.kind() != ErrorKind::numerical || (p == pmax && best == 0))
                        throw;
                    have_lower = false;
                    continue;
                }
                crit = -2.0 * opt.loglik + penalty(s.criterion, static_cast<double>(p) + 2.0, dn);
                if (best == 0 || crit < id.criterion_by_order[best - 1])
                    best_opt = opt;
                lower = std::move(opt);
                have_lower = true;
            } else {
                crit = -2.0 * gaussian_loglik(m, vars[p - 1]) +
                       penalty(s.criterion, static_cast<double>(p) + 1.0, m);
            }
            id.criterion_by_order[p - 1] = crit;
            if (best == 0 || crit < id.criterion_by_order[best - 1])
                best = p;
        }
        if (s.method == ArMethod::max_likelihood) { // the chosen order to full tolerance
            best_opt = refine_max_likelihood(y.data(), n, best_opt);
            id.criterion_by_order[best - 1] =
                -2.0 * best_opt.loglik + penalty(s.criterion, static_cast<double>(best) + 2.0, dn);
        }
        fit = s.method == ArMethod::max_likelihood ? max_likelihood_fit(y.data(), n, best_opt)
                                                   : fit_order(s.method, y.data(), n, best);
    }
    id.order = static_cast<std::size_t>(fit.a.size());
    id.coef = fit.a;
    id.coef_se = fit.a_se;
    id.var_w = fit.var_w;
    id.var_w_se = fit.var_w_se;
    id.var_v = fit.var_v;
    id.var_v_se = fit.var_v_se;
    id.loglik = fit.loglik;
    id.aic = -2.0 * fit.loglik + 2.0 * fit.free_parameters;
    id.bic = -2.0 * fit.loglik + fit.free_parameters * std::log(fit.nobs);
    id.criterion_value = s.criterion == Criterion::aic ? id.aic : id.bic;

    // 5. Diagnostics.
    const std::size_t m = fit.residuals.size();
    std::size_t lags = s.ljung_box_lags;
    if (lags == 0)
        lags = std::max<std::size_t>(std::min<std::size_t>(10, m / 5), id.order + 1);
    const LjungBox lb = ljung_box(fit.residuals.data(), m, lags, id.order);
    id.lb_lags = lb.lags;
    id.lb_q = lb.q;
    id.lb_p = lb.p;
    const JarqueBera rjb = jarque_bera(fit.residuals.data(), m);
    id.resid_jb_stat = rjb.stat;
    id.resid_jb_p = rjb.p;
    id.roots = characteristic_roots(id.coef);
    id.max_root_modulus = std::abs(id.roots.front());
    id.stationary = id.max_root_modulus < 1.0;
    id.residuals = std::move(fit.residuals);
    id.pretreated = std::move(y);
    return id;
}

} // namespace gyrf::core
