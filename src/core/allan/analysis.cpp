#include "allan/analysis.hpp"

#include "allan/all_tau.hpp"
#include "allan/confidence.hpp"
#include "util/error.hpp"
#include "util/hot_loops.hpp"
#include "util/huge_pages.hpp"
#include "util/two_halves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <unordered_map>

namespace gyrf::core {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// OADEV's sums come from allan/all_tau (every factor to the largest at once,
// O(N log N)) rather than a pass each when there are at least 64 factors and
// their passes would cost more: measured on 1e6 samples, the FFT sums to
// m = 1e5 took 0.16 s, the passes 0.56 ns a term, so past about 250 N
// terms. Below 2^16 samples both cost a few ms and every set of 64 factors or
// more goes through the FFT (the Stable32 all-tau tables among them).
constexpr std::size_t kAllTauMinFactors = 64;
constexpr double kAllTauMinTermsPerSample = 250.0;
constexpr std::size_t kAllTauAlwaysBelow = 65536;
// From this many taus on, the EDFs and intervals are taken on two threads,
// and the two readings of the noise terms side by side.
constexpr std::size_t kParallelIntervals = 4096;

// Whether every one of y[0..n) is finite and within +-limit (a NaN fails the
// comparison): one vectorised pass; the element-by-element loop that names
// the first bad sample runs only when this fails (it cost 6-9 % of a 1e7
// analysis).
GYRF_HOT_CLONES
bool all_within(const double *y, std::size_t n, double limit)
{
    int bad = 0;
#pragma omp simd reduction(| : bad)
    for (std::size_t i = 0; i < n; ++i)
        bad |= !(std::abs(y[i]) <= limit);
    return bad == 0;
}
} // namespace

std::unique_ptr<AllanResult> AllanAnalysis::run(const double *x, std::size_t n, double rate_hz)
{
    if (n < 3)
        fail(ErrorKind::not_enough_data, "Allan analysis needs at least 3 samples, got " + std::to_string(n));
    // Squared second differences of the angle must stay finite: beyond
    // 1e150 (and with the rate's 1/tau0) they overflow to inf and every
    // deviation and noise type would be invented.
    constexpr double kLargest = 1e150;
    const bool checked_all = all_within(x, n, kLargest);
    for (size_t i = 0; !checked_all && i < n; ++i) {
        if (!std::isfinite(x[i]))
            fail(ErrorKind::bad_data, "sample " + std::to_string(i) + " is not finite");
        if (std::abs(x[i]) > kLargest) {
            char value[32];
            std::snprintf(value, sizeof value, "%.6g", x[i]);
            fail(ErrorKind::bad_data, "sample " + std::to_string(i) + " = " + value +
                                                      " is beyond +-1e150, where the variances overflow: scale the input");
        }
    }
    const double tau0 = 1.0 / rate_hz;
    const AllanStat stat = settings.stat;
    AngleSeries &angle = angle_;
    reserve_huge(angle, n + 1);
    if (!settings.angle_input)
        rate_to_angle(x, n, tau0, angle);
    else
        angle.assign(x, x + n);
    const std::size_t N = angle.size();
    const std::size_t max_m = max_averaging_factor(stat, N);
    std::vector<std::size_t> factors;
    auto r = std::make_unique<AllanResult>();
    if (settings.taus == AllanTaus::explicit_list) {
        for (std::size_t m : settings.explicit_m) {
            if (m <= max_m)
                factors.push_back(m);
            else
                r->skipped.push_back(static_cast<double>(m));
        }
    } else {
        // m tau0 <= limit * n tau0 (the record spans n sample periods).
        const auto limit_m = static_cast<std::size_t>(std::floor(settings.tau_limit * static_cast<double>(n) + 1e-9));
        factors = averaging_factors(static_cast<int>(settings.taus), std::max<std::size_t>(1, std::min(max_m, limit_m)), settings.per_decade);
    }
    if (factors.empty())
        fail(ErrorKind::not_enough_data,
                   "no averaging factor fits " + std::to_string(N) + " angle samples (largest valid m: " +
                       std::to_string(max_m) + ")");
    const bool hadamard = allan_stat_info(stat).difference_order == 3;
    // Noise type per factor, in increasing m. Where the B1 fallback would
    // rest on fewer than 4 averages (the last taus of a record), the type
    // found at the next shorter tau is kept: B1 on 2 or 3 averages is noise
    // itself (measured: alpha +1 at m = N/2.6 of a random walk, EDF 54
    // instead of ~2, which then dominated the noise-term fit). With 4 the
    // agreement with Stable32's noise types in the reference tables stays
    // 329/356 on octave/decade taus; inheriting below 8 or 30 averages
    // lowers it to 324 and 317.
    constexpr std::size_t kMinB1Averages = 8;
    // OADEV of many taus (an all-tau run: 1e5 of them on 1e6 samples) in
    // blocks of eight consecutive factors, also what the B1 fallback of the
    // noise identification reads; the other statistics one factor at a time.
    // Both on up to two more threads past 1e7 terms (a few ms of work or
    // more, against about 0.1 ms to start the threads; the octave taus of
    // 1e7 samples: OADEV 181 -> 153 ms, MDEV 465 -> 300 ms on 2 cores).
    std::vector<DevPoint> batch;
    const auto order = static_cast<std::size_t>(allan_stat_info(stat).difference_order);
    double terms = 0.0;
    for (std::size_t m : factors)
        terms += static_cast<double>(N - std::min(N, order * m));
    const unsigned hw = std::max(1u, std::min(3u, std::thread::hardware_concurrency()));
    const unsigned threads = terms > 1e7 ? hw : 1u;
    // The lag-1 noise identifications need no deviation: the same threads
    // take them beside the deviations' passes (at 1e7 samples their factor-1
    // and factor-2 passes are a third of the analysis), in increasing m, the
    // order of decreasing cost.
    std::vector<std::size_t> ascending(factors);
    const bool increasing = std::adjacent_find(factors.begin(), factors.end(), std::greater_equal<>()) == factors.end();
    if (!increasing) {
        std::sort(ascending.begin(), ascending.end());
        ascending.erase(std::unique(ascending.begin(), ascending.end()), ascending.end());
    }
    // Each factor's place among the ascending ones (vectors, not maps: an
    // all-tau set of 1e7 samples has 1e6 factors), and where the OADEV batch
    // holds each ascending factor (npos: not in it; the last of duplicates).
    constexpr std::size_t npos = ~std::size_t(0);
    std::vector<std::size_t> rank(factors.size());
    for (std::size_t i = 0; i < factors.size(); ++i)
        rank[i] = increasing ? i
                             : static_cast<std::size_t>(std::lower_bound(ascending.begin(), ascending.end(), factors[i]) -
                                                        ascending.begin());
    std::vector<std::size_t> batch_of(ascending.size(), npos);
    std::vector<std::size_t> lag1_factors;
    for (std::size_t m : ascending)
        if (lag1_identifiable(N, m))
            lag1_factors.push_back(m);
    std::vector<int> lag1_alpha(lag1_factors.size());
    const SideWork noise_ids{lag1_factors.size(), [&](std::size_t k) {
                                 lag1_alpha[k] = identify_noise(angle, lag1_factors[k], tau0, hadamard, kNaN);
                             }};
    const bool all_at_once = stat == AllanStat::oadev && factors.size() >= kAllTauMinFactors &&
                             (terms >= kAllTauMinTermsPerSample * static_cast<double>(N) || N < kAllTauAlwaysBelow);
    if (all_at_once) {
        // Many taus (an all-tau or dense per-decade set): every factor's sum
        // at once by FFT (allan/all_tau), those whose estimated error is too
        // large for it summed directly, beside the noise identifications.
        const AllTauSums fast = oadev_sums_all(angle, ascending.back(), noise_ids);
        std::vector<std::size_t> direct;
        batch.resize(factors.size());
        for (std::size_t i = 0; i < factors.size(); ++i) {
            const std::size_t m = factors[i];
            batch_of[rank[i]] = i;
            if (fast.rel_error[m] <= kAllTauTolerance) {
                const double terms_m = static_cast<double>(N - 2 * m), tau = static_cast<double>(m) * tau0;
                batch[i] = {std::sqrt(fast.sum[m] / (2.0 * terms_m * tau * tau)), terms_m};
            } else {
                direct.push_back(m);
            }
        }
        const std::vector<DevPoint> summed = oadev_many(angle, direct, tau0, threads);
        for (std::size_t k = 0; k < direct.size(); ++k) {
            const auto j = static_cast<std::size_t>(std::lower_bound(ascending.begin(), ascending.end(), direct[k]) - ascending.begin());
            batch[batch_of[j]] = summed[k];
        }
    } else if (stat == AllanStat::oadev) {
        batch = oadev_many(angle, factors, tau0, threads, noise_ids);
        for (std::size_t i = 0; i < factors.size(); ++i)
            batch_of[rank[i]] = i;
    } else {
        batch = deviations_many(stat, angle, factors, tau0, threads, noise_ids);
    }
    auto oadev_variance = [&](std::size_t j) { // for the B1 fallback, ascending[j]
        if (batch_of[j] != npos)
            return batch[batch_of[j]].dev * batch[batch_of[j]].dev;
        const std::size_t m = ascending[j];
        const std::size_t mo = std::min(m, max_averaging_factor(AllanStat::oadev, N));
        const double d = allan_deviation(AllanStat::oadev, angle, mo, tau0).dev;
        return d * d;
    };
    std::vector<int> alpha_of(ascending.size()), fit_alpha_of(ascending.size()); // by ascending index
    int previous_alpha = 0, previous_lag1_alpha = 0;
    std::size_t next_lag1 = 0;
    for (std::size_t j = 0; j < ascending.size(); ++j) {
        const std::size_t m = ascending[j];
        const bool lag1 = lag1_identifiable(N, m);
        if (lag1)
            previous_alpha = lag1_alpha[next_lag1++]; // lag1_factors is this loop's lag-1 part, in order
        else if (j == 0 || (N + m - 1) / m >= kMinB1Averages)
            previous_alpha = identify_noise(angle, m, tau0, hadamard, oadev_variance(j));
        alpha_of[j] = previous_alpha;
        // The noise-term fit models each point's variance from its EDF, so it
        // takes the noise type only from the lag-1 ACF and carries the last
        // one to longer taus: one B1 misreading on a random walk (alpha +1,
        // EDF 214 instead of ~7) otherwise pins the fit to that point.
        if (lag1 || j == 0)
            previous_lag1_alpha = previous_alpha;
        fit_alpha_of[j] = previous_lag1_alpha;
    }
    // Each tau's EDF and interval (Boost's chi-squared quantiles, a few us a
    // tau): on two threads for a long set (an all-tau run of 1e7 samples has
    // 1e6), even and odd taus apart (the same values whichever thread).
    const std::size_t count = factors.size();
    std::vector<int> alphas(count);
    for (std::size_t fi = 0; fi < count; ++fi)
        alphas[fi] = alpha_of[rank[fi]];
    std::vector<double> edfs(count, kNaN), los(count, kNaN), his(count, kNaN);
    auto intervals = [&](std::size_t first) {
        for (std::size_t fi = first; fi < count; fi += 2) {
            try {
                edfs[fi] = equivalent_dof(stat, alphas[fi], factors[fi], N);
                if (edfs[fi] > 0.0 && std::isfinite(edfs[fi]))
                    chi2_interval(batch[fi].dev, edfs[fi], settings.level, los[fi], his[fi]);
            } catch (const Error &) {
                // EDF undefined for this (alpha, m, N): the interval stays NaN.
            }
        }
    };
    if (count >= kParallelIntervals) {
        run_halves([&] { intervals(0); }, [&] { intervals(1); });
    } else {
        intervals(0);
        intervals(1);
    }
    for (std::vector<double> *v : {&r->af, &r->tau, &r->dev, &r->count, &r->alpha, &r->edf, &r->lo, &r->hi, &r->simple})
        v->reserve(count);
    for (std::size_t fi = 0; fi < count; ++fi) {
        const std::size_t m = factors[fi];
        const DevPoint &p = batch[fi];
        r->af.push_back(static_cast<double>(m));
        r->tau.push_back(static_cast<double>(m) * tau0);
        r->dev.push_back(p.dev);
        r->count.push_back(p.count);
        r->alpha.push_back(alphas[fi]);
        r->edf.push_back(edfs[fi]);
        r->lo.push_back(los[fi]);
        r->hi.push_back(his[fi]);
        r->simple.push_back(p.count > 0 ? p.dev / std::sqrt(p.count) : kNaN);
    }
    std::vector<double> fit_edf, fit_alpha;
    fit_edf.reserve(count);
    fit_alpha.reserve(count);
    for (std::size_t i = 0; i < factors.size(); ++i) {
        const int alpha = fit_alpha_of[rank[i]];
        double edf = r->edf[i];
        if (alpha != alpha_of[rank[i]]) {
            try {
                edf = equivalent_dof(stat, alpha, factors[i], N);
            } catch (const Error &) {
                edf = kNaN;
            }
        }
        fit_edf.push_back(edf);
        fit_alpha.push_back(alpha);
    }
    // The fit asks for the same EDFs and kernel correlations at every
    // iteration of every weighted fit (Greenhall's kernels were 40 % of a
    // short record's analysis): each (noise types, tau) computed once. Only
    // the fit's thread reads these.
    std::unordered_map<std::uint64_t, double> edf_memo, correlation_memo;
    auto memo_key = [](int a, int b, std::size_t i) {
        return (static_cast<std::uint64_t>(i) << 8) | (static_cast<std::uint64_t>(a + 2) << 4) | static_cast<std::uint64_t>(b + 2);
    };
    const EdfOf edf_of = [&](int alpha, std::size_t i) {
        const std::uint64_t key = memo_key(alpha, 0, i);
        if (const auto it = edf_memo.find(key); it != edf_memo.end())
            return it->second;
        const double edf = equivalent_dof(stat, alpha, factors[i], N); // may throw: then nothing is kept
        edf_memo.emplace(key, edf);
        return edf;
    };
    const CorrelationOf correlation_of = [&](int a, int b, std::size_t i) {
        const std::uint64_t key = memo_key(a, b, i);
        if (const auto it = correlation_memo.find(key); it != correlation_memo.end())
            return it->second;
        const double kappa = kernel_correlation(stat, a, b, factors[i], N);
        correlation_memo.emplace(key, kappa);
        return kappa;
    };
    const TermResponse response = term_response(stat, tau0, static_cast<double>(N - 1) * tau0);
    // The two readings of the terms read the same arrays and write their own
    // results: side by side for a long set (0.3 and 0.2 s for the 1e6 taus of
    // an all-tau run of 1e7 samples).
    auto fit = [&] {
        r->fit = fit_noise_model(r->tau, r->dev, fit_edf, fit_alpha, r->lo, r->hi, static_cast<double>(N - 1) * tau0,
                                 response, edf_of, correlation_of);
    };
    auto slopes = [&] { r->slopes = slope_noise_terms(r->tau, r->dev, r->edf, r->lo, r->hi, response); };
    if (count >= kParallelIntervals) {
        run_halves(fit, slopes);
    } else {
        fit();
        slopes();
    }
    return r;
}

std::unique_ptr<AllanResult> analyze_stream(const AllanStream &stream, double level)
{
    const auto pts = stream.result();
    auto r = std::make_unique<AllanResult>();
    const double tau0 = stream.tau0();
    const std::size_t N = stream.samples() + 1; // angle samples
    std::vector<double> fit_alpha;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        if (!(pts[i].count > 0) || !(pts[i].dev > 0))
            continue;
        r->tau.push_back(pts[i].tau);
        r->dev.push_back(pts[i].dev);
        r->count.push_back(pts[i].count);
    }
    const std::size_t n = r->tau.size();
    if (n == 0)
        fail(ErrorKind::not_enough_data, "the stream has no tau with a term yet");
    for (std::size_t i = 0; i < n; ++i) {
        // Local slope of the variance, centred where both neighbours exist.
        const std::size_t lo = i > 0 ? i - 1 : i, hi = i + 1 < n ? i + 1 : i;
        double alpha = 0.0;
        if (hi > lo) {
            const double mu = 2.0 * std::log(r->dev[hi] / r->dev[lo]) / std::log(r->tau[hi] / r->tau[lo]);
            alpha = mu <= -1.75 ? 2.0 : std::max(-2.0, std::min(1.0, std::round(-mu - 1.0)));
        }
        const auto m = static_cast<std::size_t>(std::llround(r->tau[i] / tau0));
        double edf = kNaN, cl = kNaN, ch = kNaN;
        try {
            if (m <= max_averaging_factor(AllanStat::oadev, N))
                edf = equivalent_dof(AllanStat::oadev, static_cast<int>(alpha), m, N);
            if (edf > 0.0 && std::isfinite(edf))
                chi2_interval(r->dev[i], edf, level, cl, ch);
        } catch (const Error &) {
            edf = kNaN;
        }
        r->af.push_back(static_cast<double>(m));
        r->alpha.push_back(alpha);
        fit_alpha.push_back(alpha);
        r->edf.push_back(edf);
        r->lo.push_back(cl);
        r->hi.push_back(ch);
        r->simple.push_back(r->dev[i] / std::sqrt(r->count[i]));
    }
    const EdfOf edf_of = [&](int alpha, std::size_t i) {
        return equivalent_dof(AllanStat::oadev, alpha, static_cast<std::size_t>(r->af[i]), N);
    };
    const TermResponse response =
        term_response(AllanStat::oadev, tau0, static_cast<double>(N - 1) * tau0);
    const CorrelationOf correlation_of = [&](int a, int b, std::size_t i) {
        return kernel_correlation(AllanStat::oadev, a, b, static_cast<std::size_t>(r->af[i]), N);
    };
    r->fit = fit_noise_model(r->tau, r->dev, r->edf, fit_alpha, r->lo, r->hi,
                                   static_cast<double>(N - 1) * tau0, response, edf_of, correlation_of);
    r->slopes = slope_noise_terms(r->tau, r->dev, r->edf, r->lo, r->hi, response);
    return r;
}

} // namespace gyrf::core
