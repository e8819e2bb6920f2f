// IEEE Std 952-1997 Annex C noise terms of a rate gyro from its Allan curve.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace gyrf::core {

// Q, N, B, K, R in units of the rate input U/s with tau in s:
// Q [U], N [U/sqrt(s)], B [U/s], K [U/s/sqrt(s)], R [U/s^2].
struct NoiseTerms {
    std::array<double, 5> value{};
    std::array<double, 5> sigma{};
    std::array<bool, 5> found{};
};

// The datasheet reading of bias instability: the floor of the curve (its
// first interior minimum among the reliable points, EDF >= 10) divided by
// 0.664 (sqrt(2 ln2 / pi), IEEE 952 eq. C.20), with the tau where it is reached
// and that point's interval. resolved is false when the curve has no interior
// minimum (still falling at its end, or rising from its start): value is then
// an upper bound, min(dev) / 0.664.
struct BiasInstability {
    double value = 0.0, tau = 0.0, ci_low = 0.0, ci_high = 0.0;
    bool resolved = false;
};

// The IEEE 952 model fitted to an Allan curve, and how well it follows it.
struct NoiseFit {
    NoiseTerms terms;               // value, 1-sigma (delta method), found (always, for a fit)
    std::array<bool, 5> resolved{}; // interval excludes 0 and the term dominates some fitted tau
    std::array<double, 5> upper{};  // for an unresolved term: 2-sigma upper bound (else NaN)
    std::vector<double> model_dev;  // the fitted curve at every input tau
    double chi2_per_dof = 0.0;      // with the EDF-based variances alone
    double dof = 0.0;               // fitted points minus free terms
    double model_error = 0.0;       // relative model discrepancy added to each variance's sd
    double median_rel_error = 0.0;  // median |model/dev - 1| over the points with EDF >= 10
    double worst_ratio = 1.0;       // largest max(model/dev, dev/model) over those points
    double tau_min = 0.0, tau_max = 0.0; // taus the fit used
    BiasInstability bias_instability;
};

// Non-negative weighted least squares of
//   sigma^2 = 3Q^2/tau^2 + N^2/tau + (2 ln2 / pi) B^2 + K^2 tau/3 + R^2 tau^2/2
// in the squared coefficients, with diagonal weights: the variance of each
// variance estimate is m^2 (2/edf + e^2) around the model m (chi-squared with
// edf degrees of freedom, plus a relative model discrepancy e found so that
// chi^2/dof = 1; e = 0 when the model already fits within the sampling
// error), the model iterated to convergence. The correlation between
// estimates at nearby taus enters only the uncertainty (a sandwich
// covariance), never the point estimate: a generalised least-squares fit with
// strongly positively correlated residuals can put the curve outside all the
// data (Peelle's pertinent puzzle). Leading points where the curve bends
// under the white-noise line (a sensor's own low-pass filter: the log-log
// curve turns concave, which no sum of these power laws can do) are left out
// of the fit. Inputs in increasing or any order; ci_low/ci_high may be NaN.
// edf_of(alpha, i), when given, is the EDF of input point i for power-law noise
// alpha: the fit then takes each point's variance from the noise mixture its own
// model puts there (1/sqrt(edf) = sum_k f_k / sqrt(edf_k), f_k the share of term k
// in the variance), not from the one integer noise type identified at that tau,
// which at a tau shared by two terms understates the EDF (measured: N's 1-sigma
// intervals covered the truth 81 % of the time instead of 68 %).
using EdfOf = std::function<double(int alpha, std::size_t index)>;
NoiseFit fit_noise_model(const std::vector<double> &tau, const std::vector<double> &dev,
                         const std::vector<double> &edf, const std::vector<double> &alpha,
                         const std::vector<double> &ci_low, const std::vector<double> &ci_high,
                         double record_s, const EdfOf &edf_of = {});

BiasInstability bias_instability_from_floor(const std::vector<double> &tau, const std::vector<double> &dev,
                                            const std::vector<double> &edf, const std::vector<double> &ci_low,
                                            const std::vector<double> &ci_high);

// Slope-line method: for each term the point whose local log-log slope is
// nearest the term's slope (-1, -1/2, 0, +1/2, +1; within 0.25) fixes the
// asymptote, read at tau = sqrt(3), 1, (minimum), 3, sqrt(2). The relative
// uncertainty is that of the point's deviation, (ci_high - ci_low) / (2 dev).
NoiseTerms slope_noise_terms(const std::vector<double> &tau, const std::vector<double> &dev,
                             const std::vector<double> &ci_low, const std::vector<double> &ci_high);

} // namespace gyrf::core
