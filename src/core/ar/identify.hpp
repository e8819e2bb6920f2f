// The identification pipeline: validation, outliers, detrending, stationarity
// and normality tests, AR fit with order selection, diagnostics (the method
// paper's modelling step; details in include/gyrf/gyrf-ar.h).
#pragma once

#include <Eigen/Dense>

#include <complex>
#include <cstddef>
#include <vector>

namespace gyrf::core {

enum class ArMethod { yule_walker = 0, burg = 1, least_squares = 2, max_likelihood = 3 };
enum class Criterion { aic = 0, bic = 1 };

struct IdentifySettings {
    ArMethod method = ArMethod::yule_walker;
    std::size_t order = 0; // 0 = select over 1..max_order
    std::size_t max_order = 10;
    Criterion criterion = Criterion::bic;
    int detrend = 1;       // 0 none, 1 mean, 2 linear
    int outliers = 1;      // 0 off, 1 flag, 2 replace, 3 reject
    double outlier_threshold = 5.0;
    std::size_t outlier_window = 50;
    std::size_t ljung_box_lags = 0; // 0 = automatic
};

struct Identification {
    std::size_t n = 0;
    double rate_hz = 0.0;
    double mean = 0.0, trend_slope = 0.0;
    ArMethod method = ArMethod::yule_walker;
    std::size_t order = 0;
    Eigen::VectorXd coef, coef_se;
    double var_w = 0.0, var_w_se = 0.0, var_v = 0.0, var_v_se = 0.0;
    double loglik = 0.0, aic = 0.0, bic = 0.0, criterion_value = 0.0;
    std::vector<double> criterion_by_order;
    std::size_t lb_lags = 0;
    double lb_q = 0.0, lb_p = 0.0;
    double adf_stat = 0.0, adf_p = 0.0;
    std::size_t adf_lags = 0;
    double jb_stat = 0.0, jb_p = 0.0, resid_jb_stat = 0.0, resid_jb_p = 0.0;
    std::vector<std::size_t> outliers;
    std::vector<std::complex<double>> roots;
    bool stationary = false;
    double max_root_modulus = 0.0;
    std::vector<double> residuals;
    std::vector<double> pretreated;
};

Identification identify(const double *x, std::size_t n, double rate_hz, const IdentifySettings &s);

} // namespace gyrf::core
