// One axis of a static recording characterised for an estimator: its
// overlapping Allan deviation (octave taus, 68 % intervals), the weighted
// IEEE 952 fit, N, K and the bias instability in SI units with their
// intervals, whether the record is long enough for K, and optionally the
// closed-loop check (a record simulated from the fitted terms, whose curve
// is compared with the measured one). Shared by `gyrf imu` and `gyrf batch`.
#pragma once

#include "input.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf_tool {

// A value with its 1-sigma (68 %) uncertainty; resolved false: `value` is
// the fit's estimate and `upper` bounds it.
struct Estimate {
    double value = NAN, sigma = NAN, upper = NAN;
    bool resolved = false;
};

// One axis: its Allan curve, terms in SI (gyro rad/s, accelerometer m/s^2
// based), the closed-loop check.
struct AxisResult {
    std::string name;
    bool accel = false;
    double to_si = 1.0;                   // input unit -> rad/s or m/s^2
    std::string input_unit;
    std::array<double, 5> base{};         // Q..R in the input's base units (for the model and the simulation)
    Estimate N, K, B_fit;                 // SI: N [u/sqrt(Hz)], K [u/s/sqrt(Hz)], B [u]
    double bias_instability = NAN, bi_low = NAN, bi_high = NAN, bi_tau = NAN;
    bool bi_resolved = false;
    double median_rel_error = NAN, worst_ratio = NAN, fit_tau_min = NAN, fit_tau_max = NAN, chi2 = NAN;
    std::vector<double> tau, dev, lo, hi, edf, model;
    // closed loop
    std::vector<double> sim_dev; // at tau (NaN where the simulation has none)
    double loop_median = NAN, loop_worst = NAN, loop_inside = NAN;
    std::size_t loop_points = 0;
    // length verdict for K
    double hours_needed = NAN; // NaN: long enough
    bool hours_lower_bound = false;
};

// "%.4g" of v, "-" when it is not finite.
std::string fmt(double v, const char *f = "%.4g");

// The median of v (NaN when empty).
double median(std::vector<double> v);

// Characterises one axis. unit: "deg/s" or "rad/s" (a gyro) or "m/s^2" (an
// accelerometer), the unit of s.values; rate in Hz. file names the record in
// errors. With closed_loop, a record of the same rate and length is simulated
// from the fitted terms (seed + index chooses its noise) and its curve
// compared with the data's: this costs about as much again as the analysis.
// Throws CommandError (the library's status and message, naming file, axis
// and sample) when the Allan analysis refuses the series.
AxisResult analyse_axis(const Series &s, const std::string &unit, double rate, const std::string &file,
                        std::uint64_t seed, std::size_t index, bool closed_loop);

} // namespace gyrf_tool
