// Diagnostics of a fitted AR model: residual whiteness and stationarity.
#pragma once

#include <Eigen/Dense>

#include <complex>
#include <cstddef>
#include <vector>

namespace gyrf::core {

struct LjungBox {
    std::size_t lags = 0;
    double q = 0.0;
    double p = 0.0; // NaN when lags <= model_df
};

// Q = m (m + 2) sum_{k=1}^{h} rho_k^2 / (m - k) with rho_k the sample
// autocorrelation of the (demeaned) residuals, p from chi-squared(h - model_df)
// (Ljung & Box 1978; as statsmodels' acorr_ljungbox with model_df).
LjungBox ljung_box(const double *e, std::size_t m, std::size_t lags, std::size_t model_df);

// Roots of z^p - a_1 z^{p-1} - ... - a_p (eigenvalues of the companion matrix),
// sorted by descending modulus.
std::vector<std::complex<double>> characteristic_roots(const Eigen::VectorXd &a);

} // namespace gyrf::core
