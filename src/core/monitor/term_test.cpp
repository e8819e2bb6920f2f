#include "monitor/term_test.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gyrf::core::monitor {

namespace {

constexpr double kGridStep = 0.8;     // successive segment lengths
constexpr std::size_t kMinSegment = 8;
constexpr double kRelease = 0.01;     // a degraded verdict stays while a segment is past this tail
constexpr double kPower = 0.9;        // "decidable": a change of rho is seen with this probability

// The upper-tail quantile of the mean of L chi^2_1 over an estimate with
// nu0 degrees of freedom (F(L, nu0)); chi^2_L / L where nu0 is huge.
double upper(std::size_t L, double nu0, double tail)
{
    const double l = static_cast<double>(L);
    if (nu0 > 1e7) {
        const boost::math::chi_squared_distribution<double> c(l);
        return boost::math::quantile(boost::math::complement(c, tail)) / l;
    }
    const boost::math::fisher_f_distribution<double> f(l, nu0);
    return boost::math::quantile(boost::math::complement(f, tail));
}

double lower(std::size_t L, double nu0, double tail)
{
    const double l = static_cast<double>(L);
    if (nu0 > 1e7) {
        const boost::math::chi_squared_distribution<double> c(l);
        return boost::math::quantile(c, tail) / l;
    }
    const boost::math::fisher_f_distribution<double> f(l, nu0);
    return boost::math::quantile(f, tail);
}

} // namespace

void TermTest::configure(const TermSettings &s)
{
    s_ = s;
    enabled_ = s.horizon >= kMinSegment && s.sigma2 > 0.0 && s.share > 0.0;
    grid_.clear();
    cum_.assign(s.horizon + 1, 0.0);
    n_ = 0;
    total_ = 0.0;
    interrupt();
    degraded_ = false;
    needed_ = std::numeric_limits<std::size_t>::max();
    if (!enabled_)
        return;
    std::vector<std::size_t> lengths;
    const double shortest = static_cast<double>(std::max(kMinSegment, s.min_length));
    for (double l = static_cast<double>(s.horizon); l >= shortest; l *= kGridStep) {
        const auto L = static_cast<std::size_t>(l);
        if (lengths.empty() || L < lengths.back())
            lengths.push_back(L);
    }
    std::reverse(lengths.begin(), lengths.end());
    const double per_segment = s.alpha / static_cast<double>(lengths.size());
    const double target = 1.0 + (s.rho * s.rho - 1.0) * s.share; // the AVAR ratio a change of rho makes
    // The null: the term grown by at most the tolerance (its AVAR ratio
    // tol_ratio); the quantiles of a sensor exactly at that margin.
    const double tol_ratio = 1.0 + (s.tolerance * s.tolerance - 1.0) * s.share;
    for (std::size_t L : lengths) {
        GridRow r{L, tol_ratio * upper(L, s.nu0, per_segment),
                  tol_ratio * upper(L, s.nu0, kRelease / static_cast<double>(lengths.size())), lower(L, s.nu0, 0.025),
                  upper(L, s.nu0, 0.025)};
        grid_.push_back(r);
        // Decidable once a change of rho would pass the alarm with kPower.
        if (needed_ == std::numeric_limits<std::size_t>::max() &&
            target * lower(L, s.nu0, 1.0 - kPower) >= r.alarm)
            needed_ = L;
    }
}

void TermTest::close_cluster()
{
    const double mean = sum_ / static_cast<double>(s_.m);
    k_ = 0;
    sum_ = 0.0;
    if (!have_first_) {
        first_ = mean;
        have_first_ = true;
        return;
    }
    have_first_ = false; // disjoint pairs: the next cluster starts a new one
    const double d = mean - first_;
    total_ += d * d / (2.0 * s_.sigma2);
    ++n_;
    cum_[n_ % cum_.size()] = total_;
}

double TermTest::segment_mean(std::size_t length) const
{
    const double before = cum_[(n_ - length) % cum_.size()];
    return (total_ - before) / static_cast<double>(length);
}

double TermTest::factor_of(double ratio) const
{
    return std::sqrt(std::max(0.0, 1.0 + (ratio - 1.0) / s_.share));
}

void TermTest::evaluate(TermResult &out)
{
    out = TermResult{};
    out.observations = n_;
    if (!enabled_)
        return;
    const std::size_t J = static_cast<std::size_t>(std::min<std::uint64_t>(n_, s_.horizon));
    if (J == 0) {
        out.decidable_in_s =
            needed_ == std::numeric_limits<std::size_t>::max() ? INFINITY : static_cast<double>(needed_) * 2.0 * s_.tau;
        return;
    }
    // The horizon's ratio, its interval from the normal approximation of
    // log F (the grid holds exact quantiles only for its own lengths).
    const double r = segment_mean(J);
    const double spread = 1.96 * std::sqrt(2.0 / static_cast<double>(J) + 2.0 / s_.nu0);
    out.ratio = r;
    out.ratio_low = r * std::exp(-spread);
    out.ratio_high = r * std::exp(spread);
    bool alarm = false;
    double best_llr = -1.0;
    const GridRow *best = nullptr;
    double best_r = r;
    for (const GridRow &g : grid_) {
        if (g.length > J)
            break;
        const double rm = segment_mean(g.length);
        const bool past = rm > (degraded_ ? g.release : g.alarm);
        if (!past)
            continue;
        alarm = true;
        const double llr = 0.5 * static_cast<double>(g.length) * (rm - 1.0 - std::log(rm));
        if (llr > best_llr) {
            best_llr = llr;
            best = &g;
            best_r = rm;
        }
    }
    degraded_ = alarm;
    if (alarm && best) {
        out.factor = factor_of(best_r);
        out.factor_low = factor_of(best_r / best->hi);
        out.factor_high = factor_of(best_r / best->lo);
    } else {
        out.factor = factor_of(r);
        out.factor_low = factor_of(out.ratio_low);
        out.factor_high = factor_of(out.ratio_high);
    }
    if (alarm)
        out.verdict = Verdict::degraded;
    else if (J >= needed_)
        out.verdict = Verdict::consistent;
    else
        out.verdict = Verdict::undecided;
    if (J < needed_)
        out.decidable_in_s = needed_ == std::numeric_limits<std::size_t>::max()
                                 ? INFINITY
                                 : static_cast<double>(needed_ - J) * 2.0 * s_.tau;
}

} // namespace gyrf::core::monitor
