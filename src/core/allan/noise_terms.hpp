// IEEE Std 952-1997 Annex C noise terms of a rate gyro from its Allan curve.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "allan/statistics.hpp"

namespace gyrf::core {

// How one statistic's variance responds to each term (Q, N, B, K, R):
//   sigma_k^2(tau) = term_k^2 (coef[k] tau^power[k] + coef2[k] tau^power2[k])
//                    (1 - bias[k] tau / record_s)
// and nothing where applies[k] is false. See term_response().
// The IEEE 952 noise terms in gyrf_noise_term order (Q, N, B, K, R).
struct NoiseTermInfo {
    const char *name;        // "Q"
    const char *description; // "quantization noise"
};
const NoiseTermInfo *find_noise_term(int term); // nullptr outside 0..4

struct TermResponse {
    std::array<double, 5> coef{}, power{}, coef2{}, power2{}, bias{};
    std::array<bool, 5> applies{};
    double record_s = 0.0;
    // The datasheet divisor of the deviation floor: the root of the flicker
    // coefficient of the variance the floor is read on (MVAR for TDEV).
    double floor_divisor = 0.0;
    // Correlation of the statistic's variance estimates one octave apart, by
    // the dominant noise's alpha = -2, -1, 0, 1, 2 (random-walk FM .. white
    // PM): the noise-term fit's error model (noise_terms.cpp,
    // octave_correlation). Measured by simulation, per statistic.
    std::array<double, 5> octave_correlation{0.88, 0.64, 0.53, 0.42, 0.40};
    double at(int k, double tau) const;
};

// The responses of the statistics gyrf computes, for a rate input of sample
// period tau0_s over record_s seconds. With PSD coefficients h_alpha of the
// rate (N^2 = h0/2, B^2 = pi h-1, K^2 = 2 pi^2 h-2; IEEE 952 Annex C) and the
// transfer functions |H|^2 of NIST SP 1065 (x = pi tau f):
//  - AVAR (oadev, adev): 3Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 +
//    R^2 tau^2/2 (IEEE 952 eq. C.14-C.28).
//  - MVAR (mdev), |H|^2 = 2 sin^6 x / x^4: white FM h0/(4 tau), flicker FM
//    2 (27/16 ln3 - 2 ln2) h-1, random-walk FM (11 pi^2/20) tau h-2 -- the
//    SP 1065 MVAR/AVAR ratios 0.500, 0.674, 0.825 -- so N^2/(2 tau) (exactly,
//    in discrete time, N^2 (1 + tau0^2/tau^2) / (2 tau): the averaged second
//    difference of a random walk has weights whose squares sum to m^3 + m),
//    (2/pi)(27/16 ln3 - 2 ln2) B^2, (11/40) K^2 tau; white angle noise (Q)
//    averaged over m = tau/tau0 phase samples: 3 Q^2 tau0 / tau^3 exactly;
//    a ramp as in AVAR, R^2 tau^2 / 2.
//  - HVAR (hdev, ohdev; third differences of the angle / 6), |H|^2 =
//    (8/3) sin^6 x / x^2: N^2/tau as AVAR, (4 ln2 - 3/2 ln3)/pi B^2,
//    K^2 tau / 6, white angle noise 10 Q^2 / (3 tau^2) exactly (the third
//    difference has variance 20 Q^2); a ramp cancels (applies[R] false).
//  - TVAR (tdev) = tau^2/3 MVAR: each MVAR response times tau^2/3.
//  - TOTVAR (totdev): AVAR's responses with the SP 1065 bias
//    1 - a tau/T, a = 1/(3 ln2) for flicker FM and 3/4 for random-walk FM,
//    0 for white FM and white angle noise (measured: TOTDEV equals OADEV to
//    1e-4 where those dominate); a ramp's response depends on the reflected
//    record and is not tabulated, so R does not apply (read it from OADEV).
// The integrals were checked by quadrature: int sin^6/x^4 = pi/8,
// int sin^6/x^5 = 27/16 ln3 - 2 ln2, int sin^6/x^6 = 11 pi/40,
// int sin^6/x^3 = 3/2 ln2 - 9/16 ln3, int sin^6/x^2 = 3 pi/16.
TermResponse term_response(AllanStat stat, double tau0_s, double record_s);

// Q, N, B, K, R in units of the rate input U/s with tau in s:
// Q [U], N [U/sqrt(s)], B [U/s], K [U/s/sqrt(s)], R [U/s^2].
struct NoiseTerms {
    std::array<double, 5> value{};
    std::array<double, 5> sigma{};
    std::array<bool, 5> found{};
};

// The datasheet reading of bias instability: the floor of the curve (its
// first interior minimum among the reliable points, EDF >= 10) divided by
// 0.664 (sqrt(2 ln2 / pi), IEEE 952 eq. C.20; for another statistic, the
// square root of its flicker response, e.g. 0.545 for MDEV, so that the
// reading is B for every statistic; for TDEV, whose flicker part rises as
// tau, the floor of TDEV sqrt(3) / tau, i.e. of MDEV), with the tau where it
// is reached and that point's interval. resolved is false when the curve has no interior
// minimum (still falling at its end, or rising from its start): value is then
// an upper bound, min(dev) / 0.664.
struct BiasInstability {
    double value = 0.0, tau = 0.0, ci_low = 0.0, ci_high = 0.0;
    bool resolved = false;
    double divisor = 0.0; // TermResponse::floor_divisor (NaN where B is not read)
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

// Non-negative weighted least squares of the statistic's variance
//   sigma^2 = sum_k response.at(k, tau) term_k^2
// (AVAR: 3Q^2/tau^2 + N^2/tau + (2 ln2 / pi) B^2 + K^2 tau/3 + R^2 tau^2/2)
// in the squared coefficients; a term the statistic does not respond to is
// not found, with diagonal weights: the variance of each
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
// model puts there, not from the one integer noise type identified at that tau,
// which at a tau shared by two terms understates the EDF (measured: N's 1-sigma
// intervals covered the truth 81 % of the time instead of 68 %). The mixture's
// 1/edf = sum_kl f_k f_l kappa_kl / sqrt(edf_k edf_l), f_k the share of term k
// in the variance and kappa_kl = correlation_of(alpha_k, alpha_l, i)
// (kernel_correlation in confidence.hpp); without correlation_of, kappa = 1,
// the upper bound (white PM and white FM, Q and N, decorrelate as 1.47 / sqrt(m):
// with kappa = 1 N's intervals covered the truth 70.5 % of the time on 400
// five-term records, z sd 0.89, and 72 % on 300 short ones).
using EdfOf = std::function<double(int alpha, std::size_t index)>;
using CorrelationOf = std::function<double(int alpha_a, int alpha_b, std::size_t index)>;
NoiseFit fit_noise_model(const std::vector<double> &tau, const std::vector<double> &dev,
                         const std::vector<double> &edf, const std::vector<double> &alpha,
                         const std::vector<double> &ci_low, const std::vector<double> &ci_high,
                         double record_s, const TermResponse &response, const EdfOf &edf_of = {},
                         const CorrelationOf &correlation_of = {});

BiasInstability bias_instability_from_floor(const std::vector<double> &tau, const std::vector<double> &dev,
                                            const std::vector<double> &edf, const std::vector<double> &ci_low,
                                            const std::vector<double> &ci_high, const TermResponse &response);

// Slope-line method: for each term the point whose local log-log slope is
// nearest the term's slope in this statistic (power/2: AVAR -1, -1/2, 0,
// +1/2, +1; within 0.25) fixes the asymptote, sqrt(response.at(k, tau)) term;
// B is read at the curve's interior minimum (TDEV: at the minimum of
// TDEV sqrt(3)/tau). The relative uncertainty is that of the point's
// deviation, (ci_high - ci_low) / (2 dev).
// Points with EDF < 5 (or NaN) carry no term, here or in the fit.
NoiseTerms slope_noise_terms(const std::vector<double> &tau, const std::vector<double> &dev,
                             const std::vector<double> &edf, const std::vector<double> &ci_low,
                             const std::vector<double> &ci_high, const TermResponse &response);

} // namespace gyrf::core
