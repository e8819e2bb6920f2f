// AR(p) estimators of the drift model (see include/gyrf/gyrf-ar.h for the model
// and the definitions each estimator follows). x is the pre-treated series.
#pragma once

#include <Eigen/Dense>

#include <complex>

#include <cstddef>
#include <vector>

namespace gyrf::core {

struct ArFit {
    Eigen::VectorXd a;    // a_1..a_p
    Eigen::VectorXd a_se; // standard errors
    double var_w = 0.0, var_w_se = 0.0;
    double var_v = 0.0, var_v_se = 0.0;
    double loglik = 0.0;
    double nobs = 0.0;           // m, observations behind loglik (criteria use it)
    double free_parameters = 0.0;
    std::vector<double> residuals;
};

// Biased autocovariances r_0..r_maxlag (divisor n) of x (already zero-mean).
Eigen::VectorXd autocovariance_biased(const double *x, std::size_t n, std::size_t maxlag);

// Reflection (partial autocorrelation) coefficients -> AR coefficients by the
// Levinson-Durbin step-up recursion a_{m,m} = r_m, a_{m,j} = a_{m-1,j} - r_m a_{m-1,m-j}.
Eigen::VectorXd reflection_to_ar(const Eigen::VectorXd &r);
// The inverse (step-down) recursion; returns false if some |r_m| >= 1.
bool ar_to_reflection(const Eigen::VectorXd &a, Eigen::VectorXd &r);

// Innovation variance of every order 1..pmax (index p-1) and the fit for one order.
std::vector<double> yule_walker_variances(const double *x, std::size_t n, std::size_t pmax);
ArFit yule_walker(const double *x, std::size_t n, std::size_t p);

std::vector<double> burg_variances(const double *x, std::size_t n, std::size_t pmax);
ArFit burg(const double *x, std::size_t n, std::size_t p);

// Residual sums of squares of orders 1..pmax, all on the rows t = pmax..n-1.
std::vector<double> least_squares_rss_common(const double *x, std::size_t n, std::size_t pmax);
ArFit least_squares(const double *x, std::size_t n, std::size_t p);

// Exact ML of AR(p) + white measurement noise. Throws numerical when no start
// point converges.
ArFit max_likelihood(const double *x, std::size_t n, std::size_t p);

// The optimum alone (no standard errors, no residuals): what order selection
// compares. `lower`, when not null, is the optimum of order p - 1 and becomes
// one more start. The optimiser works on theta = (atanh r_1..r_p, ln var_v /
// var_w) with var_w concentrated out, using the analytic gradient.
struct MlOptimum {
    Eigen::VectorXd a;
    double var_w = 0.0, var_v = 0.0;
    double loglik = 0.0;
    Eigen::VectorXd theta;
    Eigen::MatrixXd inverse_hessian; // the optimiser's, in theta, per sample
};
// What the starts of every order are computed from, kept across the orders of
// one selection on the same series: its autocovariances and, for long
// records, its Welch spectrum. Filled by the first call that needs them.
struct MlStartData {
    Eigen::VectorXd autocovariance; // lags 0..size-1
    std::vector<double> power;      // Welch spectrum (long records only)
    std::vector<std::complex<double>> phasors;
};
// for_selection: stop at the looser tolerance order selection needs (lnL to
// about 3e-11 per sample); refine_max_likelihood then takes the chosen
// order's optimum to full tolerance. start_data (may be null): as above, for
// calls on the same x and n only; not to be shared between threads.
MlOptimum max_likelihood_optimum(const double *x, std::size_t n, std::size_t p, const MlOptimum *lower,
                                 bool for_selection, MlStartData *start_data = nullptr);
MlOptimum refine_max_likelihood(const double *x, std::size_t n, const MlOptimum &opt);
// The full fit at an optimum: standard errors from the observed information
// and the standardised innovations.
ArFit max_likelihood_fit(const double *x, std::size_t n, const MlOptimum &opt);

// Residuals x_t - sum a_i x_{t-i}, t = p..n-1.
std::vector<double> ar_residuals(const double *x, std::size_t n, const Eigen::VectorXd &a);

// Gaussian log-likelihood of m residuals with variance var: -m/2 (ln(2 pi var) + 1).
double gaussian_loglik(double m, double var);

} // namespace gyrf::core
