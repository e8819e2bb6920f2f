// Thin wrappers over Boost.Math's distributions (Debian's libboost-math-dev),
// so that the rest of the core reads like the formulas it implements.
#pragma once

#include <cstddef>

namespace gyrf::core {

// P(X > x) for X ~ chi-squared(dof); dof > 0. Returns NaN for dof <= 0.
double chi2_survival(double x, double dof);

// P(Z <= z) for Z ~ N(0, 1).
double normal_cdf(double z);

} // namespace gyrf::core
