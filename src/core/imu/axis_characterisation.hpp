// One axis of a static recording characterised for an estimator: its
// overlapping Allan deviation (octave taus, 68 % intervals), the weighted
// IEEE 952 fit, N, K and the bias instability in SI units with their
// intervals or upper bounds, whether the record is long enough for K, and
// optionally the closed-loop check (a record simulated from the fitted terms,
// whose curve is compared with the measured one).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core::imu {

// The unit of an axis's samples; values pinned to gyrf_imu_unit's.
enum class AxisUnit { deg_s = 0, rad_s = 1, m_s2 = 2 };

// A value with its 1-sigma (68 %) uncertainty; resolved false: `value` is
// the fit's estimate and `upper` bounds it.
struct Estimate {
    double value = NAN, sigma = NAN, upper = NAN;
    bool resolved = false;

    // What a single-valued parameter takes: the value when resolved, else
    // the upper bound (the value where there is none).
    double written() const { return resolved ? value : std::isfinite(upper) ? upper : value; }
};

struct AxisCharacterisation {
    std::string name;
    AxisUnit unit = AxisUnit::rad_s;
    bool accel = false;
    double to_si = 1.0;           // input unit -> rad/s or m/s^2
    std::array<double, 5> base{}; // Q..R in the input's base units (the closed loop's model)
    Estimate N, K, B_fit;         // SI: N [u/sqrt(Hz)], K [u/s/sqrt(Hz)], B [u]
    double bias_instability = NAN, bi_low = NAN, bi_high = NAN, bi_tau = NAN; // SI, s
    bool bi_resolved = false;
    double median_rel_error = NAN, worst_ratio = NAN, fit_tau_min = NAN, fit_tau_max = NAN, chi2 = NAN;
    std::vector<double> tau, dev, lo, hi, edf, model; // dev, lo, hi, model in the input unit
    // Closed loop: the simulated curve at tau (NaN where it has none).
    std::vector<double> sim_dev;
    double loop_median = NAN, loop_worst = NAN, loop_inside = NAN;
    std::size_t loop_points = 0;
    // Length verdict for K: NaN long enough (or, with hours_lower_bound,
    // "longer than this record"); +inf out of reach.
    double hours_needed = NAN;
    bool hours_lower_bound = false;
};

// Characterises x[0..n-1] in `unit` at rate_hz (> 0). With closed_loop, a
// record of the same rate and length is simulated from the fitted terms
// (seed + 1000003 index chooses its noise) and its curve compared with the
// data's where the fit was made (EDF >= 10): this costs about as much again as
// the analysis. Throws Error as AllanAnalysis::run does (too few samples; a
// sample not finite, naming "sample i").
AxisCharacterisation characterise_axis(const double *x, std::size_t n, double rate_hz, AxisUnit unit,
                                       const std::string &name, std::uint64_t seed, std::size_t index,
                                       bool closed_loop);

} // namespace gyrf::core::imu
