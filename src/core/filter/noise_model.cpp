#include "filter/noise_model.hpp"

#include "util/error.hpp"

#include <cmath>
#include <string>

namespace gyrf::core {

namespace {
// AVAR / s^2 of the Gauss-Markov process at u = tau / T.
double gauss_markov_avar(double u)
{
    return (2.0 / u) * (1.0 - (3.0 - 4.0 * std::exp(-u) + std::exp(-2.0 * u)) / (2.0 * u));
}
} // namespace

GaussMarkovPeak gauss_markov_adev_peak()
{
    // Golden-section search on [0.5, 5]: the curve rises as sqrt(u/...) and
    // falls as sqrt(2/u), one maximum in between.
    double a = 0.5, b = 5.0;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a);
    for (int i = 0; i < 80; ++i) {
        if (gauss_markov_avar(c) > gauss_markov_avar(d))
            b = d;
        else
            a = c;
        c = b - g * (b - a);
        d = a + g * (b - a);
    }
    const double u = 0.5 * (a + b);
    return {u, std::sqrt(gauss_markov_avar(u))};
}

NoiseModelParts noise_model_parts(const std::array<double, 5> &terms, double floor_tau_s, double bias_sd,
                                  double rate_hz)
{
    if (!std::isfinite(rate_hz) || !(rate_hz > 0.0))
        fail(ErrorKind::invalid_argument, "rate_hz must be > 0");
    const char *names[5] = {"Q", "N", "B", "K", "R"};
    for (int k = 0; k < 5; ++k)
        if (!std::isfinite(terms[static_cast<std::size_t>(k)]) || terms[static_cast<std::size_t>(k)] < 0.0)
            fail(ErrorKind::invalid_argument, std::string("term ") + names[k] + " must be finite and >= 0");
    const double dt = 1.0 / rate_hz, Q = terms[0], N = terms[1], B = terms[2], K = terms[3];
    NoiseModelParts p;
    p.var_v = N * N / dt + 2.0 * Q * Q / (dt * dt);
    p.rw_var = K * K * dt;
    if (B > 0.0 && std::isfinite(floor_tau_s) && floor_tau_s > 0.0) {
        const GaussMarkovPeak peak = gauss_markov_adev_peak();
        p.gm_tau_s = floor_tau_s / peak.tau_ratio;
        p.gm_sigma = std::sqrt(2.0 * std::log(2.0) / M_PI) * B / peak.dev_ratio;
        p.gm_phi = std::exp(-dt / p.gm_tau_s);
        p.gm_var = p.gm_sigma * p.gm_sigma * (1.0 - p.gm_phi * p.gm_phi);
    }
    if (std::isfinite(bias_sd) && bias_sd >= 0.0)
        p.bias_var = bias_sd * bias_sd;
    else
        p.bias_var = p.var_v + p.gm_sigma * p.gm_sigma;
    if (!(p.var_v > 0.0) && !(p.rw_var + p.gm_var > 0.0))
        fail(ErrorKind::invalid_argument, "the terms give no noise at all (N, Q, K and B are 0)");
    return p;
}

DriftModel drift_model_from_noise(const NoiseModelParts &p)
{
    DriftModel m;
    m.var_v = p.var_v;
    m.F.resize(2, 2);
    m.F << 1.0, p.gm_phi - 1.0, 0.0, p.gm_phi;
    const double s2 = p.gm_sigma * p.gm_sigma;
    m.Q.resize(2, 2);
    m.Q << p.rw_var + p.gm_var, p.gm_var, p.gm_var, p.gm_var;
    m.P0.resize(2, 2);
    m.P0 << p.bias_var + s2, s2, s2, s2;
    m.var_w = m.Q(0, 0);
    m.force_nonstationary = true; // the random walk has no stationary distribution
    return m;
}

} // namespace gyrf::core
