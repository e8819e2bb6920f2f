// A drift model for the estimators from the IEEE Std 952 noise terms of an
// Allan analysis: white measurement noise from N (and Q), the bias as a random
// walk from K plus a first-order Gauss-Markov process standing in for the
// flicker part B, its correlation time from the tau of the Allan floor.
#pragma once

#include "filter/drift_filters.hpp"

#include <array>

namespace gyrf::core {

// The maximum of the Allan deviation of a first-order Gauss-Markov process of
// stationary standard deviation s and correlation time T,
//   AVAR(tau) = (2 s^2 T / tau) [1 - (T / 2 tau) (3 - 4 e^(-tau/T) + e^(-2 tau/T))]
// (IEEE Std 952-1997, Annex C, exponentially correlated noise, with the
// process's PSD amplitude q_c^2 = 2 s^2 / T): it lies at tau = u* T and is
// c* s. Found numerically once: u* = 1.8926, c* = 0.6174.
struct GaussMarkovPeak {
    double tau_ratio; // u*
    double dev_ratio; // c*
};
GaussMarkovPeak gauss_markov_adev_peak();

// The pieces of the model, per sample period dt = 1/rate_hz (rate unit U/s):
//   var_v  = N^2 / dt + 2 Q^2 / dt^2  (white rate noise; white angle noise
//            differenced, folded in as white: an approximation of its MA(1))
//   rw_var = K^2 dt                   (random-walk increment per sample)
//   the Gauss-Markov part: T = tau_floor / u*, s = 0.664 B / c* (the ADEV floor
//            of flicker noise B is sqrt(2 ln 2 / pi) B = 0.664 B, IEEE 952
//            eq. C.20), phi = exp(-dt / T), increment variance s^2 (1 - phi^2).
// R (a deterministic ramp) has no state: remove it before filtering.
// State basis x = [drift, GM part] (the drift = random walk + GM part is the
// first component, as DriftModel's general form wants):
//   F = [[1, phi - 1], [0, phi]],  Q = [[rw + gm, gm], [gm, gm]],
//   P0 = [[p_rw + s^2, s^2], [s^2, s^2]]  with p_rw = bias_sd^2.
struct NoiseModelParts {
    double var_v = 0, rw_var = 0, gm_sigma = 0, gm_tau_s = 0, gm_phi = 0, gm_var = 0, bias_var = 0;
};
// terms: Q, N, B, K, R in the base units of gyrf_allan_noise (each >= 0; R
// unused). floor_tau_s: the tau of the Allan floor (> 0), or NaN/<= 0 when
// there is none (then no GM part: B is not modelled). bias_sd: prior standard
// deviation of the random-walk bias at the first sample; NaN or < 0 for the
// default sqrt(var_v + s^2). Throws Error(invalid_arg) for out-of-range input.
NoiseModelParts noise_model_parts(const std::array<double, 5> &terms, double floor_tau_s, double bias_sd,
                                  double rate_hz);
DriftModel drift_model_from_noise(const NoiseModelParts &parts);

} // namespace gyrf::core
