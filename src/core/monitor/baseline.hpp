// What a running IMU is checked against: one axis's characterisation (the
// noise terms `gyrf imu` writes, and its measured Allan curve when the
// baseline comes from its JSON), and the Allan variance that baseline
// predicts at a cluster time, with the degrees of freedom it is known to.
//
// The model (IEEE Std 952-1997, Annex C): white rate noise N, bias
// instability B, rate random walk K give
//   AVAR(tau) = N^2 / tau + (2 ln 2 / pi) B^2 + K^2 tau / 3
// (the flicker floor's ADEV is 0.664 B).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace gyrf::core::monitor {

struct AxisBaseline {
    std::string name;                // "gyro_x"
    bool accelerometer = false;      // an accelerometer axis (its mean moves with attitude: motion)
    double noise_density = 0.0;      // N, unit/sqrt(Hz) (rad/s/sqrt(Hz) for a gyro)
    double noise_density_rel = 0.0;  // its relative standard error (0: exact)
    double bias_instability = 0.0;   // B, unit; 0: not monitored
    double bias_instability_rel = 0.0;
    double bias_instability_tau = 0.0; // s, where the floor lies; 0: from the model
    double random_walk = 0.0;        // K, unit/s/sqrt(Hz); 0: not monitored
    double random_walk_rel = 0.0;
    double full_scale = 0.0;         // |value| at which the sensor clips; 0: unknown
    double resolution = 0.0;         // quantisation step; 0: learnt from the data
    // The baseline record's own Allan curve (s, unit^2, EDF), when known.
    std::vector<double> taus, avar, edf;
};

constexpr double kFlickerFloor = 0.44127218764403693; // 2 ln 2 / pi

// The model's AVAR at tau (s).
double model_avar(const AxisBaseline &b, double tau);

// Each term's share of the model's AVAR at tau: [N, B, K], summing to 1.
void term_shares(const AxisBaseline &b, double tau, double share[3]);

// The baseline's AVAR at tau and its EDF: the measured curve's (log-log
// interpolation between its points, the smaller EDF of the two) when tau
// lies within it (or within 5 % of its ends: a rate measured on another
// stretch) and use_measured, else the model's, its EDF from the
// terms' relative errors (2 / (relative sd of the AVAR)^2; 1e9 when exact).
void baseline_avar(const AxisBaseline &b, double tau, bool use_measured, double &avar, double &edf);

// The axes of a `gyrf imu` JSON parameter file (its "axes" array): N, B and
// K with their 68 % intervals, the Allan curve; sensor "gyroscope",
// "accelerometer" or "" for every axis. rate_hz: the file's "rate_hz".
// Error(bad_data) naming the field for a file that is not one; an axis
// whose random walk is an upper bound only is left unmonitored for K.
std::vector<AxisBaseline> baselines_from_json(const std::string &text, const std::string &sensor, double &rate_hz);

} // namespace gyrf::core::monitor
