// IEEE Std 952-1997 Annex C noise terms of a rate gyro from its Allan curve.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace gyrf::core {

// Q, N, B, K, R in units of the rate input U/s with tau in s:
// Q [U], N [U/sqrt(s)], B [U/s], K [U/s/sqrt(s)], R [U/s^2].
struct NoiseTerms {
    std::array<double, 5> value{};
    std::array<double, 5> sigma{};
    std::array<bool, 5> found{};
};

// Generalised non-negative least squares of
//   sigma^2 = 3Q^2/tau^2 + N^2/tau + (2 ln2 / pi) B^2 + K^2 tau/3 + R^2 tau^2/2
// in the squared coefficients. Each variance estimate has variance
// 2 m^2 / edf around the model m (chi-squared with edf degrees of freedom),
// and estimates at nearby taus are correlated (by an exponential model in
// octaves whose rate depends on the noise type alpha; see the .cpp); the
// model m is iterated to convergence. The exact NNLS optimum is found by
// solving all 31 non-empty active sets and keeping the best feasible one
// (five unknowns: cheap and certain). sigma: 1-sigma of each term by the delta
// method; for a term fitted as zero, the square root of the sd its square
// would have if freed (a one-sided bound). record_s: the record's length in
// s; R's sigma includes the trend a rate random walk of the fitted K takes
// over it (the two cannot be separated in one record).
NoiseTerms fit_noise_terms(const std::vector<double> &tau, const std::vector<double> &dev,
                           const std::vector<double> &edf, const std::vector<double> &alpha,
                           double record_s);

// Slope-line method: for each term the point whose local log-log slope is
// nearest the term's slope (-1, -1/2, 0, +1/2, +1; within 0.25) fixes the
// asymptote, read at tau = sqrt(3), 1, (minimum), 3, sqrt(2). The relative
// uncertainty is that of the point's deviation, (ci_high - ci_low) / (2 dev).
NoiseTerms slope_noise_terms(const std::vector<double> &tau, const std::vector<double> &dev,
                             const std::vector<double> &ci_low, const std::vector<double> &ci_high);

} // namespace gyrf::core
