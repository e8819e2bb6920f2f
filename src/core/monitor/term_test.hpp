// The sequential test of one noise term of one axis: is the Allan variance
// at the term's cluster time still the baseline's?
//
// Samples are averaged over clusters of m samples; each disjoint pair of
// clusters gives d = mean2 - mean1, and u = d^2 / (2 sigma0^2) with sigma0^2
// the baseline's AVAR at tau = m / rate. For white and random-walk noise the
// pairs are independent and, the sensor unchanged, u ~ chi^2_1, so the mean
// of L of them over the baseline's own estimate (EDF nu0) is F(L, nu0)
// distributed. A sensor whose term grew by at most `tolerance` (its AVAR
// ratio 1 + (tolerance^2 - 1) share) is the null: small real changes (a
// temperature's) are no alarm. The last `horizon` values of u are kept (a ring of cumulative
// sums); at each window end the mean over the last L, for L on a geometric
// grid from min_length (a change lasting at least that long: a disturbance
// of seconds is no degradation) up to the horizon, is tested
// against its F quantile at alpha / (grid size): the false-alarm probability
// per window is at most alpha (Bonferroni over the grid). The reported
// factor is the change segment's (the grid length whose log-likelihood ratio
// for a variance change is largest) when degraded, the horizon's otherwise.
// Everything the window end needs (thresholds, interval quantiles) is
// computed at configure(); push() and evaluate() allocate nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gyrf::core::monitor {

enum class Verdict : int { undecided = 0, consistent = 1, degraded = 2 };

struct TermSettings {
    double tau = 0.0;         // s, = m / rate
    std::size_t m = 1;        // samples per cluster
    double sigma2 = 0.0;      // the baseline's AVAR at tau
    double nu0 = 1e9;         // its EDF
    double share = 1.0;       // the term's share of it (model)
    double rho = 2.0;         // the coefficient factor a verdict must be able to see
    std::size_t horizon = 0;  // observations kept
    double alpha = 1e-6;      // false-alarm probability per evaluation
    double tolerance = 1.1;   // the coefficient may grow by this factor and stay consistent
    std::size_t min_length = 8; // the shortest change segment tested (pairs)
};

struct TermResult {
    Verdict verdict = Verdict::undecided;
    double ratio = 0.0, ratio_low = 0.0, ratio_high = 0.0;    // AVAR / baseline over the horizon, 95 %
    double factor = 0.0, factor_low = 0.0, factor_high = 0.0; // the term's coefficient / baseline, 95 %
    double decidable_in_s = 0.0; // data still needed for a verdict (0: decided; inf: never at this horizon)
    std::uint64_t observations = 0;
};

class TermTest {
public:
    // Allocates the ring and the grid; enabled() from then on.
    void configure(const TermSettings &s);
    bool enabled() const { return enabled_; }
    const TermSettings &settings() const { return s_; }

    // One sample (the hot path: a sum and a compare).
    void push(double y)
    {
        sum_ += y;
        if (++k_ < s_.m)
            return;
        close_cluster();
    }
    // Drops the clusters under way (motion, a gap): no pair spans it.
    void interrupt()
    {
        k_ = 0;
        sum_ = 0.0;
        have_first_ = false;
    }
    // The verdict and estimates at a window end (keeps the hysteresis state).
    void evaluate(TermResult &out);

    // Observations a verdict needs (SIZE_MAX: more than the horizon holds).
    std::size_t needed() const { return needed_; }
    // The factor from an AVAR ratio: sqrt(1 + (r - 1) / share), >= 0.
    double factor_of(double ratio) const;

private:
    void close_cluster();
    double segment_mean(std::size_t length) const; // mean u of the last length observations

    TermSettings s_;
    bool enabled_ = false;
    std::size_t k_ = 0;
    double sum_ = 0.0, first_ = 0.0;
    bool have_first_ = false;
    std::vector<double> cum_; // cum_[n % (horizon + 1)] = sum of the first n values of u
    std::uint64_t n_ = 0;
    double total_ = 0.0;
    struct GridRow {
        std::size_t length;
        double alarm, release; // thresholds on the mean u: raise, and stay raised
        double lo, hi;         // the ratio's 95 % interval: [r / hi, r / lo]
    };
    std::vector<GridRow> grid_;
    std::size_t needed_ = 0;
    bool degraded_ = false;
};

} // namespace gyrf::core::monitor
