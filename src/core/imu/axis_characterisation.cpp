#include "imu/axis_characterisation.hpp"

#include "allan/analysis.hpp"
#include "allan/confidence.hpp"
#include "allan/statistics.hpp"
#include "imu/closed_loop_sim.hpp"
#include "util/median.hpp"

#include <algorithm>

namespace gyrf::core::imu {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// The hours a record needs so that K's 68 % interval is within +-20 %.
// Resolved K: its relative sigma falls as 1 / sqrt(T) (the EDF at a fixed tau
// grows as the record), so T (sigma / 0.2 K)^2. Unresolved: K at its upper
// bound would dominate the other fitted terms from the tau where K^2 tau / 3
// exceeds N^2 / tau + 0.4413 B^2 (AVAR, IEEE 952 C.14-C.20); the record must
// reach that tau with EDF >= 12.5 there (a deviation within ~+-20 %, 68 %),
// found from the EDF of random-walk FM (SP 1065) -- a lower bound, since the
// true K is below its upper bound.
void length_verdict(AxisCharacterisation &a, double rate, std::size_t n)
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
        if (samples > 10 * m && m <= max_averaging_factor(AllanStat::oadev, samples + 1) &&
            equivalent_dof(AllanStat::oadev, -2, m, samples + 1) >= 12.5) {
            // At or below this record's length the bound says nothing more
            // than "longer than this record" (K is below its upper bound).
            a.hours_needed = hours > T_h * 1.0001 ? hours : NAN;
            return;
        }
    }
}

// The simulated curve of the fitted terms against the measured one, where
// the fit was made and the measured point is reliable (EDF >= 10).
void closed_loop_check(AxisCharacterisation &a, double rate, std::size_t n, std::uint64_t seed, std::size_t index)
{
    std::size_t max_m = 1;
    for (double t : a.tau)
        max_m = std::max(max_m, static_cast<std::size_t>(std::llround(t * rate)));
    const SimulatedAllan sim = simulate_allan(a.base, rate, n, seed + 1000003u * index, max_m);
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
}

} // namespace

AxisCharacterisation characterise_axis(const double *x, std::size_t n, double rate_hz, AxisUnit unit,
                                       const std::string &name, std::uint64_t seed, std::size_t index,
                                       bool closed_loop)
{
    AxisCharacterisation a;
    a.name = name;
    a.unit = unit;
    a.accel = unit == AxisUnit::m_s2;
    a.to_si = unit == AxisUnit::deg_s ? kDegToRad : 1.0;
    AllanAnalysis analysis; // OADEV, octave taus, 68 % intervals: the settings' defaults
    const std::unique_ptr<AllanResult> r = analysis.run(x, n, rate_hz);
    a.tau = r->tau;
    a.dev = r->dev;
    a.lo = r->lo;
    a.hi = r->hi;
    a.edf = r->edf;
    a.model = r->fit.model_dev;
    for (std::size_t k = 0; k < 5; ++k) {
        // A term the statistic does not read: 0 with no sigma.
        const bool found = r->fit.terms.found[k];
        const double v = found ? r->fit.terms.value[k] : 0.0, sd = found ? r->fit.terms.sigma[k] : NAN;
        if (found)
            a.base[k] = v;
        const bool resolved = r->fit.resolved[k];
        const double upper = resolved ? NAN : r->fit.upper[k];
        const Estimate e{v * a.to_si, sd * a.to_si, upper * a.to_si, resolved};
        if (k == 1)
            a.N = e;
        else if (k == 3)
            a.K = e;
        else if (k == 2)
            a.B_fit = e;
    }
    const BiasInstability &bi = r->fit.bias_instability;
    a.bias_instability = bi.value * a.to_si;
    a.bi_low = bi.ci_low * a.to_si;
    a.bi_high = bi.ci_high * a.to_si;
    a.bi_tau = bi.tau;
    a.bi_resolved = bi.resolved;
    a.median_rel_error = r->fit.median_rel_error;
    a.worst_ratio = r->fit.worst_ratio;
    a.fit_tau_min = r->fit.tau_min;
    a.fit_tau_max = r->fit.tau_max;
    a.chi2 = r->fit.chi2_per_dof;

    length_verdict(a, rate_hz, n);
    if (closed_loop)
        closed_loop_check(a, rate_hz, n, seed, index);
    return a;
}

} // namespace gyrf::core::imu
