// Confidence intervals of Allan-family deviations: power-law noise
// identification and equivalent degrees of freedom.
#pragma once

#include "allan/statistics.hpp"

#include <cstddef>
#include <vector>

namespace gyrf::core {

// Equivalent degrees of freedom (Greenhall & Riley 2004 for the finite-difference
// variances; NIST SP 1065 Table 7 for TOTDEV, Table 5 simple forms outside
// alpha -2..0). N angle samples. Throws invalid_argument for unsupported alpha.
double equivalent_dof(AllanStat stat, int alpha, std::size_t m, std::size_t N);

// Correlation (-1..1) of the errors that two independent power-law components,
// alpha_a and alpha_b (-2..2), put into one estimate of the statistic at
// averaging factor m on N angle samples: the variance of the estimate of their
// mixture is sum_ab s_a s_b kappa_ab 2 / sqrt(edf_a edf_b), s the shares of the
// variance. 1 for alpha_a == alpha_b. From the Greenhall & Riley (2004)
// kernels that equivalent_dof uses (TOTDEV: those of the overlapping Allan
// variance). Throws invalid_argument as equivalent_dof does. Pure, thread-safe.
double kernel_correlation(AllanStat stat, int alpha_a, int alpha_b, std::size_t m, std::size_t N);

// Chi-squared interval of dev at confidence level (two-sided).
void chi2_interval(double dev, double edf, double level, double &low, double &high);

// Power-law noise exponent alpha (integer -2..+2) at averaging factor m from
// the angle series x, by the lag-1 autocorrelation method (Riley & Greenhall
// 2004, "Power law noise identification using the lag 1 autocorrelation"),
// with d_max = 2 (3 for Hadamard statistics). Where fewer than 30 decimated
// points remain it falls back to the B1 ratio (Barnes 1969) against the
// overlapping Allan variance avar_m; returns 0 (white FM) if neither applies.
int identify_noise(const AngleSeries &x, std::size_t m, double tau0, bool hadamard, double avar_m);

// Whether identify_noise can use the lag-1 ACF at factor m on n angle samples
// (at least 30 decimated points); otherwise it falls back to the B1 ratio.
inline bool lag1_identifiable(std::size_t n, std::size_t m) { return (n + m - 1) / m >= 30; }

} // namespace gyrf::core
