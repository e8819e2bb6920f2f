// The noise parameters of the flight controllers' EKFs, from the continuous
// densities: PX4's EKF2 and ArduPilot's EKF3 both add, at each prediction
// step of dt seconds, a delta-angle (delta-velocity) variance of (p dt)^2 for
// a noise parameter p and a bias-rate variance of (q dt)^2 for a bias noise
// parameter q (PX4 Ekf::predictCovariance in src/modules/ekf2/EKF/covariance.cpp
// with the noise input of derivation.py predict_covariance; ArduPilot
// NavEKF3_core::CovariancePrediction: daxVar = sq(dt*_gyrNoise), dAngBiasVar =
// sq(sq(dt)*_gyroBiasProcessNoise) on a delta-angle bias state). White rate
// noise of density N integrates to a delta-angle variance N^2 dt, and a rate
// random walk K to a bias variance K^2 dt per step, so p = N / sqrt(dt) and
// q = K / sqrt(dt). Derivation and sources: docs/imu-params.md "PX4 and
// ArduPilot".
#pragma once

#include "imu/imu_characterisation.hpp"

#include <string>

namespace gyrf::core::imu {

// A firmware parameter: its name, what it holds, the firmware's default and
// accepted range (the parameter definitions: PX4 src/modules/ekf2/module.yaml,
// ArduPilot libraries/AP_NavEKF3/AP_NavEKF3.cpp var_info).
struct EkfParameter {
    const char *name;
    bool accelerometer, random_walk; // which term of which sensor
    double firmware_default, min, max;
    const char *unit;
};

struct EkfValue {
    double bench = 0.0;   // the converted bench value (with --inflate)
    double written = 0.0; // clamped into the parameter's range
    bool below_min = false, above_max = false;
    Chosen from;          // the term it came from
    double inflate = 1.0; // --inflate, in bench
};

// The parameter's value from c at a filter step of dt seconds.
EkfValue ekf_value(const ImuCharacterisation &c, const EkfParameter &p, double dt);

// The comment lines that go above the parameter in its file: the bench value
// beside the firmware default, the clamp if any, and a warning when the value
// is far below the default (a static bench log holds no vibration).
std::string ekf_comment(const EkfParameter &p, const EkfValue &v, double dt);

// ArduPilot EKF3's prediction step at a main loop rate: the whole number of
// frames nearest EKF_TARGET_DT = 12 ms (ardupilot.cpp).
double ardupilot_ekf3_dt(double loop_hz);

} // namespace gyrf::core::imu
