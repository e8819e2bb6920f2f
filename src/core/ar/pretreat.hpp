// Pre-treatment of a static gyro record before time-series modelling (method
// paper, section 2: the series must be stationary, normal and zero-mean), and
// the tests that report whether it is.
#pragma once

#include <cstddef>
#include <vector>

namespace gyrf::core {

// Throws bad_data naming the first non-finite sample.
void require_finite(const double *x, std::size_t n);

struct OutlierScan {
    std::vector<std::size_t> indices; // ascending
    std::vector<double> medians;      // window median at each index (replacement value)
};

// Hampel identifier: x_i is an outlier when |x_i - med_i| > threshold * 1.4826 *
// MAD_i, med_i and MAD_i taken over x[i-h .. i+h] (clipped at the ends; h = 0:
// the whole series). 1.4826 = 1/Phi^-1(3/4) makes the MAD a consistent estimate of
// a Gaussian standard deviation (Hampel 1974). Where the local MAD is 0 (heavily
// quantised output), the MAD of the whole series is used instead, so a spike in
// a flat window is still found without flagging every quantisation step.
OutlierScan hampel_outliers(const std::vector<double> &x, std::size_t half_window, double threshold);

struct Detrended {
    double mean = 0.0;  // removed mean, or the line's value at the midpoint
    double slope = 0.0; // removed slope per second (linear only)
};

// In place: mode 0 none, 1 mean, 2 least-squares line against t = k / rate_hz.
Detrended detrend(std::vector<double> &x, int mode, double rate_hz);

struct JarqueBera {
    double stat = 0.0;
    double p = 0.0;
};

// JB = n/6 (S^2 + (K-3)^2/4) with the biased (moment) skewness S and kurtosis
// K (Jarque & Bera 1987); p from chi-squared with 2 degrees of freedom.
JarqueBera jarque_bera(const double *x, std::size_t n);

struct AdfResult {
    double stat = 0.0;
    double p = 0.0;
    std::size_t lags = 0;
    std::size_t nobs = 0;
};

// Augmented Dickey-Fuller test with a constant (no trend), the number of lagged
// differences chosen by AIC over 0..maxlag, maxlag = ceil(12 (n/100)^(1/4))
// capped at n/2 - 2 (Schwert 1989), every candidate fitted on the same
// observations; the final regression refitted with the chosen lag on all the
// observations it can use. This is the procedure of statsmodels' adfuller(x,
// regression="c", autolag="AIC"). p-value: MacKinnon (1994) response surface.
// Throws not_enough_data when n is too small for one lag.
AdfResult adf_test(const double *x, std::size_t n);

// MacKinnon (1994) approximate p-value of the ADF tau statistic, one
// integrated variable, regression with constant ("c").
double mackinnon_p_constant(double tau);

} // namespace gyrf::core
