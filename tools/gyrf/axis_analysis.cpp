// The per-axis characterisation of axis_analysis.hpp.
#include "axis_analysis.hpp"

#include "common.hpp"
#include "handles.hpp"
#include "imu_sim.hpp"

#include <gyrf/gyrf.h>

#include <algorithm>
#include <cstdio>

namespace gyrf_tool {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// The hours a record needs so that K's 68 % interval is within +-20 %.
// Resolved K: its relative sigma falls as 1 / sqrt(T) (the EDF at a fixed tau
// grows as the record), so T (sigma / 0.2 K)^2. Unresolved: K at its upper
// bound would dominate the other fitted terms from the tau where K^2 tau / 3
// exceeds N^2 / tau + 0.4413 B^2 (AVAR, IEEE 952 C.14-C.20); the record must
// reach that tau with EDF >= 12.5 there (a deviation within ~+-20 %, 68 %),
// found from the EDF of random-walk FM (SP 1065; gyrf_allan_edf) -- a lower
// bound, since the true K is below its upper bound.
void length_verdict(AxisResult &a, double rate, std::size_t n)
{
    const double T_h = static_cast<double>(n) / rate / 3600.0;
    if (a.K.resolved && a.K.value > 0.0) {
        const double rel = a.K.sigma / a.K.value;
        if (rel > 0.2)
            a.hours_needed = T_h * (rel / 0.2) * (rel / 0.2);
        return;
    }
    const double K = std::isfinite(a.K.upper) ? a.K.upper / a.to_si : a.base[3];
    if (!(K > 0.0))
        return;
    const double N = a.base[1], B = a.base[2];
    // K^2 tau^2 / 3 - 0.4413 B^2 tau - N^2 = 0
    const double qa = K * K / 3.0, qb = -(2.0 * std::log(2.0) / M_PI) * B * B, qc = -N * N;
    const double tau_k = (-qb + std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
    const auto m = static_cast<std::size_t>(std::max(1.0, std::round(tau_k * rate)));
    a.hours_lower_bound = true;
    a.hours_needed = INFINITY;
    for (double hours = T_h; hours < 1e6; hours *= 1.1) {
        const auto samples = static_cast<std::size_t>(hours * 3600.0 * rate);
        double edf = 0.0;
        if (samples > 10 * m && gyrf_allan_edf(GYRF_ALLAN_OADEV, -2, m, samples + 1, &edf) == GYRF_OK && edf >= 12.5) {
            // At or below this record's length the bound says nothing more
            // than "longer than this record" (K is below its upper bound).
            a.hours_needed = hours > T_h * 1.0001 ? hours : NAN;
            return;
        }
    }
}

} // namespace

std::string fmt(double v, const char *f)
{
    if (!std::isfinite(v))
        return "-";
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

double median(std::vector<double> v)
{
    if (v.empty())
        return NAN;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

AxisResult analyse_axis(const Series &s, const std::string &unit, double rate, const std::string &file,
                        std::uint64_t seed, std::size_t index, bool closed_loop)
{
    AxisResult a;
    a.name = s.column;
    a.input_unit = unit;
    a.accel = unit == "m/s^2";
    a.to_si = unit == "deg/s" ? kDegToRad : 1.0;
    AllanHandle h;
    h.set(GYRF_ALLAN_PARAM_STAT, GYRF_ALLAN_OADEV);
    h.set(GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_OCTAVE);
    h.set(GYRF_ALLAN_PARAM_CI_LEVEL, 0.683);
    const gyrf_status st = gyrf_allan_compute(h.h, s.values.data(), s.values.size(), rate);
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), file + ": " + s.column + ": " +
                                                   status_message(st, with_source_line(gyrf_allan_last_error(h.h), "sample ", s))};
    a.tau = h.array(GYRF_ALLAN_TAU);
    a.dev = h.array(GYRF_ALLAN_DEV);
    a.lo = h.array(GYRF_ALLAN_CI_LOW);
    a.hi = h.array(GYRF_ALLAN_CI_HIGH);
    a.edf = h.array(GYRF_ALLAN_EDF);
    a.model = h.array(GYRF_ALLAN_MODEL_DEV);
    for (int k = 0; k < 5; ++k) {
        double v = 0.0, sd = NAN;
        if (gyrf_allan_noise(h.h, GYRF_NOISE_FIT, static_cast<gyrf_noise_term>(k), &v, &sd) == GYRF_OK)
            a.base[static_cast<std::size_t>(k)] = v;
        int resolved = 0;
        double upper = NAN;
        gyrf_allan_noise_bound(h.h, static_cast<gyrf_noise_term>(k), &resolved, &upper);
        Estimate e{v * a.to_si, sd * a.to_si, upper * a.to_si, resolved != 0};
        if (k == GYRF_NOISE_N)
            a.N = e;
        else if (k == GYRF_NOISE_K)
            a.K = e;
        else if (k == GYRF_NOISE_B)
            a.B_fit = e;
    }
    a.bias_instability = h.fit(GYRF_FIT_BIAS_INSTABILITY) * a.to_si;
    a.bi_low = h.fit(GYRF_FIT_BIAS_INSTABILITY_LOW) * a.to_si;
    a.bi_high = h.fit(GYRF_FIT_BIAS_INSTABILITY_HIGH) * a.to_si;
    a.bi_tau = h.fit(GYRF_FIT_BIAS_INSTABILITY_TAU);
    a.bi_resolved = h.fit(GYRF_FIT_BIAS_INSTABILITY_RESOLVED) == 1.0;
    a.median_rel_error = h.fit(GYRF_FIT_MEDIAN_REL_ERROR);
    a.worst_ratio = h.fit(GYRF_FIT_WORST_RATIO);
    a.fit_tau_min = h.fit(GYRF_FIT_TAU_MIN);
    a.fit_tau_max = h.fit(GYRF_FIT_TAU_MAX);
    a.chi2 = h.fit(GYRF_FIT_CHI2_PER_DOF);

    length_verdict(a, rate, s.values.size());
    if (!closed_loop)
        return a;
    // Closed loop: the fitted terms simulated at the data's rate and length,
    // compared with the measured curve where the fit was made (EDF >= 10).
    std::size_t max_m = 1;
    for (double t : a.tau)
        max_m = std::max(max_m, static_cast<std::size_t>(std::llround(t * rate)));
    const SimulatedAllan sim = simulate_allan(a.base, rate, s.values.size(), seed + 1000003u * index, max_m);
    a.sim_dev.assign(a.tau.size(), NAN);
    std::vector<double> rel;
    std::size_t inside = 0;
    for (std::size_t i = 0; i < a.tau.size(); ++i) {
        for (std::size_t j = 0; j < sim.tau.size(); ++j)
            if (std::abs(sim.tau[j] - a.tau[i]) <= 1e-9 * a.tau[i])
                a.sim_dev[i] = sim.dev[j];
        if (!std::isfinite(a.sim_dev[i]) || !(a.edf[i] >= 10.0) || a.tau[i] < a.fit_tau_min * (1 - 1e-9) ||
            a.tau[i] > a.fit_tau_max * (1 + 1e-9))
            continue;
        const double r = a.sim_dev[i] / a.dev[i];
        rel.push_back(std::abs(r - 1.0));
        a.loop_worst = std::max(std::isfinite(a.loop_worst) ? a.loop_worst : 1.0, std::max(r, 1.0 / r));
        inside += a.sim_dev[i] >= a.lo[i] && a.sim_dev[i] <= a.hi[i];
    }
    a.loop_points = rel.size();
    a.loop_median = median(rel);
    a.loop_inside = rel.empty() ? NAN : static_cast<double>(inside) / static_cast<double>(rel.size());
    return a;
}

} // namespace gyrf_tool
