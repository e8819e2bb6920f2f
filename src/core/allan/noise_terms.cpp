#include "allan/noise_terms.hpp"
#include "util/name_table.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>

namespace gyrf::core {

double TermResponse::at(int k, double tau) const
{
    const auto i = static_cast<std::size_t>(k);
    if (!applies[i])
        return 0.0;
    const double shrink = bias[i] != 0.0 && record_s > 0.0 ? std::max(0.0, 1.0 - bias[i] * tau / record_s) : 1.0;
    const double second = coef2[i] != 0.0 ? coef2[i] * std::pow(tau, power2[i]) : 0.0;
    return (coef[i] * std::pow(tau, power[i]) + second) * shrink;
}

namespace {
constexpr NoiseTermInfo kNoiseTerms[] = {
    {"Q", "quantization noise"}, {"N", "angle random walk"}, {"B", "bias instability"},
    {"K", "rate random walk"},   {"R", "rate ramp"},
};
} // namespace

const NoiseTermInfo *find_noise_term(int term)
{
    return row_of_value(kNoiseTerms, term);
}

TermResponse term_response(AllanStat stat, double tau0_s, double record_s)
{
    const double ln2 = std::log(2.0), ln3 = std::log(3.0);
    TermResponse r;
    r.record_s = record_s;
    r.applies.fill(true);
    r.power = {-2.0, -1.0, 0.0, 1.0, 2.0};
    r.coef = {3.0, 1.0, 2.0 * ln2 / M_PI, 1.0 / 3.0, 0.5}; // AVAR
    const AllanStatInfo &info = allan_stat_info(stat);
    switch (info.response) {
    case TermFamily::allan: break;
    case TermFamily::modified:
    case TermFamily::time:
        r.power[0] = -3.0;
        r.coef = {3.0 * tau0_s, 0.5, 2.0 / M_PI * (27.0 / 16.0 * ln3 - 2.0 * ln2), 11.0 / 40.0, 0.5};
        r.coef2[1] = 0.5 * tau0_s * tau0_s;
        r.power2[1] = -3.0;
        if (info.response == TermFamily::time)
            for (std::size_t k = 0; k < 5; ++k) {
                r.coef[k] /= 3.0;
                r.coef2[k] /= 3.0;
                r.power[k] += 2.0;
                r.power2[k] += 2.0;
            }
        break;
    case TermFamily::hadamard:
        r.coef = {10.0 / 3.0, 1.0, (4.0 * ln2 - 1.5 * ln3) / M_PI, 1.0 / 6.0, 0.0};
        r.applies[4] = false;
        // Third differences decorrelate neighbouring octaves far more than
        // second ones: 1000 realisations of 2^14 samples per noise type
        // (white and flicker PM as differenced white and 1/f-filtered
        // noise, white FM, flicker FM, random-walk FM; tests/studies/
        // octave_correlation.py), the variance
        // estimates at m and 2m for m = 4..256, correlations averaged over m
        // (sd about 0.03 each). With the Allan table the fit on HDEV
        // overstated the uncertainty of N, B and K (their 68 % intervals
        // covered the truth on 75-81 % of 300 five-term records).
        r.octave_correlation = stat == AllanStat::hdev ? std::array<double, 5>{0.44, 0.30, 0.20, 0.17, 0.16}
                                                       : std::array<double, 5>{0.53, 0.43, 0.31, 0.28, 0.26};
        break;
    case TermFamily::total:
        r.bias = {0.0, 0.0, 1.0 / (3.0 * ln2), 0.75, 0.0};
        r.applies[4] = false;
        break;
    }
    for (std::size_t k = 0; k < 5; ++k)
        if (info.unread_terms & (1u << k))
            r.applies[k] = false;
    r.floor_divisor = std::sqrt(info.response == TermFamily::time ? 3.0 * r.coef[2] : r.coef[2]);
    return r;
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Terms rest only on points at least this reliable (gyrf-allan.h).
constexpr double kTermMinEdf = 5.0;
constexpr int kTerms = 5;
std::vector<int> columns_of(int set)
{
    std::vector<int> cols;
    for (int k = 0; k < kTerms; ++k)
        if (set & (1 << k))
            cols.push_back(k);
    return cols;
}

Eigen::MatrixXd select_columns(const Eigen::MatrixXd &A, const std::vector<int> &cols)
{
    Eigen::MatrixXd As(A.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t j = 0; j < cols.size(); ++j)
        As.col(static_cast<Eigen::Index>(j)) = A.col(cols[j]);
    return As;
}

struct SubsetFit {
    int set = 0; // bit k: term k free (positive); the others held at zero
    Eigen::VectorXd c;
    double rss = std::numeric_limits<double>::infinity();
};

// Exact NNLS over five unknowns: the optimum is the unconstrained LS solution
// of some active set, so solve all 31 and keep the best feasible one. Each
// subset is screened on the 5 x 5 normal matrix of the column-scaled design
// (a few hundred flops instead of a QR of the whole design: the fit calls this
// hundreds of times), and the chosen one is solved again by QR for its exact
// coefficients and residual. The full QR search is the fallback should the
// two disagree on feasibility.
SubsetFit nnls_by_qr(const Eigen::MatrixXd &A, const Eigen::VectorXd &b, int allowed)
{
    SubsetFit best;
    for (int set = 1; set < (1 << kTerms); ++set) {
        if (set & ~allowed)
            continue;
        const std::vector<int> cols = columns_of(set);
        if (static_cast<Eigen::Index>(cols.size()) > A.rows())
            continue;
        const Eigen::MatrixXd As = select_columns(A, cols);
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
        if (qr.rank() < static_cast<Eigen::Index>(cols.size()))
            continue;
        const Eigen::VectorXd c = qr.solve(b);
        if ((c.array() < 0.0).any())
            continue;
        const double rss = (As * c - b).squaredNorm();
        if (rss < best.rss)
            best = {set, c, rss};
    }
    return best;
}

SubsetFit nnls_by_subsets(const Eigen::MatrixXd &A, const Eigen::VectorXd &b, int allowed = (1 << kTerms) - 1)
{
    const Eigen::Index p = A.cols();
    Eigen::VectorXd scale(p);
    for (Eigen::Index j = 0; j < p; ++j) {
        const double norm = A.col(j).norm();
        scale[j] = norm > 0 && std::isfinite(norm) ? 1.0 / norm : 0.0;
    }
    const Eigen::MatrixXd As = A * scale.asDiagonal();
    const Eigen::MatrixXd G = As.transpose() * As;
    const Eigen::VectorXd g = As.transpose() * b;
    const double bb = b.squaredNorm();
    // The screen runs hundreds of times per analysis: matrices of at most
    // 5 x 5 on the stack (no allocation; a 200-sample analysis spent a third
    // of its time in malloc and free here).
    using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kTerms, kTerms>;
    using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kTerms, 1>;
    int best_set = 0;
    double best_rss = std::numeric_limits<double>::infinity();
    for (int set = 1; set < (1 << kTerms); ++set) {
        if (set & ~allowed)
            continue;
        std::array<int, kTerms> cols{};
        Eigen::Index k = 0;
        bool usable = true;
        for (int j = 0; j < kTerms; ++j)
            if (set & (1 << j)) {
                cols[static_cast<std::size_t>(k++)] = j;
                usable = usable && scale[j] > 0;
            }
        if (k > A.rows() || !usable)
            continue;
        Small Gs(k, k);
        SmallVector gs(k);
        for (Eigen::Index i = 0; i < k; ++i) {
            gs[i] = g[cols[static_cast<std::size_t>(i)]];
            for (Eigen::Index j = 0; j < k; ++j)
                Gs(i, j) = G(cols[static_cast<std::size_t>(i)], cols[static_cast<std::size_t>(j)]);
        }
        const Eigen::LDLT<Small> ldlt(Gs);
        if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
            continue;
        const SmallVector c = ldlt.solve(gs);
        if ((c.array() < 0.0).any())
            continue;
        const double rss = bb - c.dot(gs);
        // The condition estimate (the costliest test) only for a set that
        // would otherwise win: the same set wins as with it tested first.
        if (rss < best_rss && ldlt.rcond() > 1e-13) {
            best_rss = rss;
            best_set = set;
        }
    }
    if (best_set != 0) {
        const std::vector<int> cols = columns_of(best_set);
        const Eigen::MatrixXd Ac = select_columns(A, cols);
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ac);
        if (qr.rank() == static_cast<Eigen::Index>(cols.size())) {
            const Eigen::VectorXd c = qr.solve(b);
            if (!(c.array() < 0.0).any())
                return {best_set, c, (Ac * c - b).squaredNorm()};
        }
    }
    return nnls_by_qr(A, b, allowed);
}

// Correlation of overlapping Allan-variance estimates one octave apart, by
// dominant power-law noise alpha (PSD of the rate ~ f^alpha), measured on 400
// realisations of 2^14 samples per type (octave m = 1..1024): white PM 0.40,
// flicker PM 0.42, white FM 0.53, flicker FM 0.64, random-walk FM 0.86. On
// 300 realisations of 2^21 samples (m = 4..65536, the records the noise
// terms are fitted on) random-walk FM gave 0.87-0.92, mean 0.88, and 0.68 /
// 0.50 two / three octaves apart (the kernel below with 0.88: 0.67 / 0.47;
// with 0.86 it gave 0.63 / 0.42 and K's intervals were too narrow); white FM
// 0.52 / 0.22 / 0.09, as before. These are TermResponse's default table; the
// Hadamard statistics carry their own (term_response). Interpolated in alpha.
double octave_correlation(const std::array<double, 5> &table, double alpha)
{
    if (!std::isfinite(alpha))
        return table[2];
    const double a = std::min(2.0, std::max(-2.0, alpha)) + 2.0;
    const int i = std::min(3, static_cast<int>(a));
    return table[i] + (a - i) * (table[i + 1] - table[i]);
}

// The Matern-3/2 distance d with (1 + d) exp(-d) = rho: the step per octave
// of the warped axis below (bisection; rho in (0, 1)).
double matern_step(double rho)
{
    double lo = 0.0, hi = 50.0;
    for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((1.0 + mid) * std::exp(-mid) > rho ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// Correlation matrix of the estimates: the Matern-3/2 kernel (1 + d) exp(-d)
// of the distance d = |u_i - u_j| on a warped axis u whose step between
// neighbouring taus is matern_step(rho) per octave spanned. The same
// simulation gave, 1 / 2 / 3 octaves apart, white FM 0.53 / 0.19 / 0.07,
// flicker FM 0.64 / 0.25 / 0.07, random-walk FM 0.86 / 0.65 / 0.48; the
// kernel gives 0.53 / 0.17 / 0.05, 0.64 / 0.29 / 0.11, 0.86 / 0.63 / 0.42,
// where an exponential rho^octaves (used before) overstates the white-FM
// correlations two and three octaves apart by 1.5-2x and with them the
// uncertainty of N (its intervals covered the truth 82 % of the time instead
// of 68 %). Any PD kernel of the distance on a monotone axis is PD, so the
// matrix always factors.
Eigen::MatrixXd estimate_correlation(const std::vector<double> &log2_tau, const std::vector<double> &step)
{
    const auto n = static_cast<Eigen::Index>(log2_tau.size());
    std::vector<double> u(log2_tau.size(), 0.0);
    for (std::size_t i = 1; i < u.size(); ++i)
        u[i] = u[i - 1] + 0.5 * (step[i] + step[i - 1]) * std::abs(log2_tau[i] - log2_tau[i - 1]);
    Eigen::MatrixXd C(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j) {
            const double d = std::abs(u[static_cast<std::size_t>(i)] - u[static_cast<std::size_t>(j)]);
            C(i, j) = (1.0 + d) * std::exp(-d);
        }
    return C;
}
} // namespace

namespace {
// Points whose variance estimate is at least this reliable count for the
// goodness of fit and the bias-instability floor.
constexpr double kReliableEdf = 10.0;

// Leading points to leave out: while the log-log slope over the next octave
// is flatter than the slope over the octave after it by more than its noise
// (the curve is concave there), the point lies in the sensor's own filter
// band. A sum of the five power laws is convex in log-log, so no fit can
// follow that stretch; fitting it drags N low. At most a third of the points
// go, and only while the curve still falls towards its floor.
std::size_t band_limited_prefix(const std::vector<double> &tau, const std::vector<double> &dev,
                                const std::vector<double> &edf)
{
    const std::size_t n = tau.size();
    auto next_octave = [&](std::size_t i) {
        std::size_t j = i + 1;
        while (j < n && tau[j] < 2.0 * tau[i] * (1.0 - 1e-9))
            ++j;
        return j;
    };
    auto slope = [&](std::size_t i, std::size_t j) {
        return std::log(dev[j] / dev[i]) / std::log(tau[j] / tau[i]);
    };
    auto slope_sd = [&](std::size_t i, std::size_t j) { // sd of log dev is about 1/sqrt(2 edf)
        return std::sqrt(0.5 / edf[i] + 0.5 / edf[j]) / std::log(tau[j] / tau[i]);
    };
    std::size_t skip = 0;
    while (skip < n / 3) {
        const std::size_t j = next_octave(skip);
        const std::size_t k = j < n ? next_octave(j) : n;
        if (k >= n)
            break;
        const double s1 = slope(skip, j), s2 = slope(j, k);
        const double margin = 0.02 + 2.0 * std::hypot(slope_sd(skip, j), slope_sd(j, k));
        if (!(s1 > s2 + margin) || s2 > -0.25)
            break;
        ++skip;
    }
    // Past a concave start, a stretch steeper than white noise is the
    // filter's roll-off, not quantization noise (which shows at the very
    // shortest taus of a sensor that does not filter): it goes too.
    while (skip > 0 && skip < n / 3) {
        const std::size_t j = next_octave(skip);
        if (j >= n)
            break;
        const double margin = 0.02 + 2.0 * slope_sd(skip, j);
        if (!(slope(skip, j) < -0.5 - margin))
            break;
        ++skip;
    }
    return skip;
}

struct WeightedFit {
    SubsetFit fit;
    Eigen::VectorXd coef = Eigen::VectorXd::Zero(kTerms); // squared terms, zeros outside the set
    Eigen::VectorXd model;                                // fitted variance at each row
    Eigen::VectorXd var;                                  // variance of each variance estimate
    double chi2 = 0.0;                                    // sum (v - m)^2 / var
};

// Diagonal WLS with the model-based variances m^2 (2/edf + e^2), iterated
// until the active set and the model settle.
WeightedFit fit_diagonal(const Eigen::MatrixXd &X, const Eigen::VectorXd &v, const Eigen::VectorXd &e, double eps,
                         int allowed)
{
    const Eigen::Index rows = X.rows();
    WeightedFit out;
    Eigen::VectorXd model = v;
    for (int pass = 0; pass < 12; ++pass) {
        Eigen::VectorXd w(rows), var(rows);
        for (Eigen::Index r = 0; r < rows; ++r) {
            const double m = std::max(model[r], 1e-300);
            var[r] = m * m * (2.0 / e[r] + eps * eps);
            w[r] = 1.0 / std::sqrt(var[r]);
        }
        const Eigen::MatrixXd A = w.asDiagonal() * X;
        const Eigen::VectorXd b = w.cwiseProduct(v);
        const SubsetFit next = nnls_by_subsets(A, b, allowed);
        if (next.set == 0)
            break;
        Eigen::VectorXd full = Eigen::VectorXd::Zero(kTerms);
        const std::vector<int> cols = columns_of(next.set);
        for (std::size_t j = 0; j < cols.size(); ++j)
            full[cols[j]] = next.c[static_cast<Eigen::Index>(j)];
        const Eigen::VectorXd next_model = X * full;
        const bool settled = pass > 0 && next.set == out.fit.set &&
                             ((next_model - model).cwiseAbs().array() <= 1e-7 * model.array()).all();
        out.fit = next;
        out.coef = full;
        model = next_model;
        if (settled)
            break;
    }
    out.model = model;
    out.var.resize(rows);
    out.chi2 = 0.0;
    for (Eigen::Index r = 0; r < rows; ++r) {
        const double m = std::max(model[r], 1e-300);
        out.var[r] = m * m * (2.0 / e[r] + eps * eps);
        out.chi2 += (v[r] - model[r]) * (v[r] - model[r]) / out.var[r];
    }
    return out;
}
} // namespace

BiasInstability bias_instability_from_floor(const std::vector<double> &tau, const std::vector<double> &dev,
                                            const std::vector<double> &edf, const std::vector<double> &ci_low,
                                            const std::vector<double> &ci_high, const TermResponse &response)
{
    BiasInstability out;
    out.divisor = response.applies[2] ? response.floor_divisor : std::numeric_limits<double>::quiet_NaN();
    // The B reading of a point: its deviation over the flicker response there.
    auto scale_at = [&](std::size_t i) { return 1.0 / std::sqrt(response.at(2, tau[i])); };
    std::vector<std::size_t> pts;
    for (std::size_t i = 0; i < tau.size(); ++i)
        if (dev[i] > 0.0 && std::isfinite(edf[i]) && edf[i] >= kReliableEdf)
            pts.push_back(i);
    if (pts.size() < 3) { // a short record: take every point
        pts.clear();
        for (std::size_t i = 0; i < tau.size(); ++i)
            if (dev[i] > 0.0)
                pts.push_back(i);
    }
    std::sort(pts.begin(), pts.end(), [&](std::size_t i, std::size_t j) { return tau[i] < tau[j]; });
    if (!response.applies[2]) { // not read from this statistic: nothing to report
        out.value = out.tau = out.ci_low = out.ci_high = std::numeric_limits<double>::quiet_NaN();
        return out;
    }
    if (pts.empty())
        return out;
    // The floor is sought on the B readings (for every statistic but TDEV
    // the deviation itself over a constant).
    std::vector<double> level(tau.size(), 0.0);
    for (std::size_t i : pts)
        level[i] = dev[i] * scale_at(i);
    // The datasheet reading at point i: its deviation and interval / 0.664.
    auto reading_at = [&](std::size_t i, bool resolved) {
        out.value = level[i];
        out.tau = tau[i];
        out.ci_low = ci_low[i] * scale_at(i);
        out.ci_high = ci_high[i] * scale_at(i);
        out.resolved = resolved;
        return out;
    };
    // The first interior point below its predecessor that is the lowest from
    // half its tau to four times it: the bottom of the bucket, not a wiggle
    // of a dense tau grid, and not a dip the long, noisy taus happen to take
    // after the curve has turned up. Both ends of that window only move
    // forward with q, so a monotone deque gives its minimum: O(n) (an
    // all-tau curve has 1e5 points).
    std::deque<std::size_t> window; // positions r in pts, level increasing
    std::size_t lo = 0, hi = 0;     // window = pts[lo .. hi)
    for (std::size_t q = 1; q + 1 < pts.size(); ++q) {
        const std::size_t i = pts[q];
        while (hi < pts.size() && tau[pts[hi]] <= 4.0 * tau[i]) {
            while (!window.empty() && level[pts[window.back()]] >= level[pts[hi]])
                window.pop_back();
            window.push_back(hi++);
        }
        while (tau[pts[lo]] < 0.5 * tau[i])
            ++lo;
        while (window.front() < lo)
            window.pop_front();
        if (!(level[i] < level[pts[q - 1]]))
            continue;
        const bool has_later = hi > q + 1;
        if (has_later && !(level[pts[window.front()]] < level[i]))
            return reading_at(i, true);
    }
    std::size_t imin = pts[0];
    for (std::size_t i : pts)
        if (level[i] < level[imin])
            imin = i;
    return reading_at(imin, false);
}

NoiseFit fit_noise_model(const std::vector<double> &tau, const std::vector<double> &dev,
                         const std::vector<double> &edf, const std::vector<double> &alpha,
                         const std::vector<double> &ci_low, const std::vector<double> &ci_high,
                         double record_s, const TermResponse &response, const EdfOf &edf_of,
                         const CorrelationOf &correlation_of)
{
    NoiseFit out;
    out.terms.sigma.fill(kNaN);
    out.upper.fill(kNaN);
    out.model_dev.assign(tau.size(), kNaN);
    out.chi2_per_dof = kNaN;
    out.median_rel_error = kNaN;
    out.worst_ratio = kNaN;
    out.bias_instability = bias_instability_from_floor(tau, dev, edf, ci_low, ci_high, response);
    // Usable points in increasing tau.
    std::vector<std::size_t> use;
    for (std::size_t i = 0; i < tau.size(); ++i)
        if (dev[i] * dev[i] > 0.0 && tau[i] > 0.0 && edf[i] >= kTermMinEdf)
            use.push_back(i);
    std::sort(use.begin(), use.end(), [&](std::size_t i, std::size_t j) { return tau[i] < tau[j]; });
    if (use.empty())
        return out;
    std::vector<double> t_all, d_all, e_all;
    for (std::size_t i : use) {
        t_all.push_back(tau[i]);
        d_all.push_back(dev[i]);
        e_all.push_back(std::isfinite(edf[i]) && edf[i] > 0 ? edf[i] : 1.0);
    }
    const std::size_t skip = band_limited_prefix(t_all, d_all, e_all);
    // At most 20 points per decade enter the fit: a dense tau grid adds points
    // that carry almost no information of their own (neighbours share nearly
    // all their data) but would cost time in the subset search.
    std::vector<std::size_t> rows_of; // indices into use
    double last_log = -std::numeric_limits<double>::infinity();
    for (std::size_t q = skip; q < use.size(); ++q) {
        const double lt = std::log10(t_all[q]);
        if (lt >= last_log + 0.05 - 1e-12 || q + 1 == use.size()) {
            rows_of.push_back(q);
            last_log = lt;
        }
    }
    const auto rows = static_cast<Eigen::Index>(rows_of.size());
    Eigen::MatrixXd X(rows, kTerms);
    Eigen::VectorXd v(rows), e(rows);
    std::vector<double> log2_tau, decorrelation;
    for (Eigen::Index r = 0; r < rows; ++r) {
        const std::size_t q = rows_of[static_cast<std::size_t>(r)];
        const std::size_t i = use[q];
        for (int k = 0; k < kTerms; ++k)
            X(r, k) = response.at(k, tau[i]);
        v[r] = dev[i] * dev[i];
        e[r] = e_all[q];
        log2_tau.push_back(std::log2(tau[i]));
        decorrelation.push_back(
            matern_step(octave_correlation(response.octave_correlation, i < alpha.size() ? alpha[i] : kNaN)));
    }
    out.tau_min = t_all[rows_of.front()];
    out.tau_max = t_all[rows_of.back()];

    // One fit over the terms in `allowed`: the point estimate, first with the
    // sampling error alone; if the model does not fit within it (real
    // sensors: a filter corner, a temperature hump), a relative model
    // discrepancy eps is added to every point's sd, found by bisection so
    // that chi^2/dof = 1.
    auto dof_of = [&](const WeightedFit &f) {
        return static_cast<double>(rows) - static_cast<double>(columns_of(f.fit.set).size());
    };
    auto fit_terms = [&](int allowed, double &eps) {
        WeightedFit f = fit_diagonal(X, v, e, 0.0, allowed);
        eps = 0.0;
        if (f.fit.set == 0 || !(dof_of(f) > 0) || f.chi2 <= dof_of(f))
            return f;
        double lo = 0.0, hi = 1.0;
        WeightedFit at_hi = fit_diagonal(X, v, e, hi, allowed);
        while (at_hi.chi2 > dof_of(at_hi) && hi < 1e3) {
            hi *= 4.0;
            at_hi = fit_diagonal(X, v, e, hi, allowed);
        }
        for (int it = 0; it < 40 && hi - lo > 2e-3 * hi; ++it) {
            const double mid = 0.5 * (lo + hi);
            const WeightedFit m = fit_diagonal(X, v, e, mid, allowed);
            (m.chi2 > dof_of(m) ? lo : hi) = mid;
        }
        eps = hi;
        return fit_diagonal(X, v, e, eps, allowed);
    };
    // Uncertainty: sandwich covariance of the diagonal WLS estimate under the
    // correlated errors, Cov = (A'A)^-1 A' C A (A'A)^-1 with A the weighted
    // design and C the correlation of the estimates.
    const Eigen::MatrixXd C = estimate_correlation(log2_tau, decorrelation);
    auto sd_of_squared = [&](const WeightedFit &f, int set, int k) {
        const std::vector<int> cols = columns_of(set);
        if (static_cast<Eigen::Index>(cols.size()) > rows)
            return kNaN;
        Eigen::VectorXd w(rows);
        for (Eigen::Index r = 0; r < rows; ++r)
            w[r] = 1.0 / std::sqrt(f.var[r]);
        const Eigen::MatrixXd As = select_columns(w.asDiagonal() * X, cols);
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
        if (qr.rank() < static_cast<Eigen::Index>(cols.size()))
            return kNaN;
        const Eigen::MatrixXd bread = (As.transpose() * As).inverse();
        const Eigen::MatrixXd cov = bread * (As.transpose() * C * As) * bread;
        for (std::size_t j = 0; j < cols.size(); ++j)
            if (cols[j] == k)
                return std::sqrt(std::max(0.0, cov(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j))));
        return kNaN;
    };
    // sd of each squared term: from the chosen set, or, for a term held at
    // zero, the sd it would have if freed alongside the others.
    auto squared_sds = [&](const WeightedFit &f) {
        std::array<double, kTerms> sd2{};
        for (int k = 0; k < kTerms; ++k)
            sd2[k] = sd_of_squared(f, f.fit.set | (1 << k), k);
        return sd2;
    };
    // Resolved: the 1-sigma interval of the squared term excludes 0 and the
    // term is the largest of the five at some fitted tau.
    auto dominates_some_tau = [&](const WeightedFit &f, int k) {
        for (Eigen::Index r = 0; r < rows; ++r) {
            int best = 0;
            for (int j = 1; j < kTerms; ++j)
                if (f.coef[j] * X(r, j) > f.coef[best] * X(r, best))
                    best = j;
            if (best == k && f.coef[k] > 0)
                return true;
        }
        return false;
    };
    auto is_resolved = [&](const WeightedFit &f, const std::array<double, kTerms> &sd2, int k) {
        return dominates_some_tau(f, k) && std::isfinite(sd2[k]) && f.coef[k] > sd2[k];
    };

    // Fit all five; a term that dominates no fitted tau only bounds (its
    // bound from the fit that still had it free) and is refitted as zero, so
    // that it neither bends the curve where it was not fitted (a small
    // quantization term extrapolated below the fitted taus) nor borrows from
    // the others; then, one at a time, an unresolved term the data do not
    // need. A term that shapes the curve (removing it costs chi^2 >= 4) but
    // whose interval includes 0 stays in the curve and is still reported as
    // unresolved, with its bound.
    int allowed = 0;
    for (int k = 0; k < kTerms; ++k)
        if (response.applies[static_cast<std::size_t>(k)])
            allowed |= 1 << k;
    const int applicable = allowed;
    double eps = 0.0;
    WeightedFit wf = fit_terms(allowed, eps);
    if (wf.fit.set == 0)
        return out;
    if (edf_of) {
        // Each point's EDF from the mixture the model puts there: Q is white
        // PM (alpha 2), N white FM (0), B flicker FM (-1), K and R random-walk
        // FM (-2); refitted once (the shares barely move after that).
        const int term_alpha[kTerms] = {2, 0, -1, -2, -2};
        // Computed only for the terms present at a point (Greenhall's EDF is
        // not cheap).
        auto edf_k = [&](Eigen::Index r, int k) {
            try {
                return edf_of(term_alpha[k], use[rows_of[static_cast<std::size_t>(r)]]);
            } catch (const std::exception &) {
                return kNaN;
            }
        };
        auto kappa = [&](Eigen::Index r, int k, int l) {
            if (term_alpha[k] == term_alpha[l] || !correlation_of)
                return 1.0;
            try {
                const double c = correlation_of(term_alpha[k], term_alpha[l], use[rows_of[static_cast<std::size_t>(r)]]);
                return std::isfinite(c) ? c : 1.0;
            } catch (const std::exception &) {
                return 1.0;
            }
        };
        for (int pass = 0; pass < 1; ++pass) {
            for (Eigen::Index r = 0; r < rows; ++r) {
                double total = 0.0;
                bool ok = true;
                for (int k = 0; k < kTerms; ++k)
                    total += wf.coef[k] * X(r, k);
                // share_k / sqrt(edf_k) of each term present at this point
                std::array<double, kTerms> part{};
                for (int k = 0; k < kTerms && ok; ++k) {
                    const double share = total > 0 ? wf.coef[k] * X(r, k) / total : 0.0;
                    if (share <= 0.0)
                        continue;
                    const double d = edf_k(r, k);
                    ok = std::isfinite(d) && d > 0;
                    part[static_cast<std::size_t>(k)] = share / std::sqrt(d);
                }
                double inv_edf = 0.0;
                for (int k = 0; k < kTerms && ok; ++k)
                    for (int l = 0; l < kTerms; ++l)
                        if (part[static_cast<std::size_t>(k)] > 0 && part[static_cast<std::size_t>(l)] > 0)
                            inv_edf += part[static_cast<std::size_t>(k)] * part[static_cast<std::size_t>(l)] *
                                       (k == l ? 1.0 : kappa(r, k, l));
                if (ok && inv_edf > 0)
                    e[r] = 1.0 / inv_edf;
            }
            const WeightedFit next = fit_terms(allowed, eps);
            if (next.fit.set == 0)
                break;
            wf = next;
        }
    }
    std::array<double, kTerms> sd2 = squared_sds(wf);
    for (int k = 0; k < kTerms; ++k)
        out.upper[k] = std::isfinite(sd2[k]) ? std::sqrt(wf.coef[k] + 2.0 * sd2[k]) : kNaN;
    for (int round = 0; round < kTerms; ++round) {
        int drop = 0;
        for (int k = 0; k < kTerms; ++k)
            if ((allowed & (1 << k)) && !dominates_some_tau(wf, k))
                drop |= 1 << k;
        if (drop == 0) {
            // An unresolved term whose removal the data do not object to
            // (chi^2 up by less than 4, about 2 sigma) goes too: left in, it
            // trades off against the resolved terms and inflates their
            // uncertainty (white noise alone: a B fitted to the last tau made
            // N's intervals cover the truth 80 % of the time, not 68 %).
            double best = 4.0;
            for (int k = 0; k < kTerms; ++k) {
                if (!(allowed & (1 << k)) || is_resolved(wf, sd2, k) || (allowed & ~(1 << k)) == 0)
                    continue;
                const WeightedFit alt = fit_diagonal(X, v, e, eps, allowed & ~(1 << k));
                if (alt.fit.set != 0 && alt.chi2 - wf.chi2 < best) {
                    best = alt.chi2 - wf.chi2;
                    drop = 1 << k;
                }
            }
        }
        // K and R share the last taus, where a record cannot tell a rate
        // ramp from the trend its own rate random walk takes (see R's sd
        // below); an NNLS that put the whole rise into R and none into K
        // would report the walk as a ramp. When K dominates no tau but the
        // fit with K free and R held at zero is as good (chi^2 up by less
        // than 4, the test for dropping any term), R is the term that goes:
        // over 400 synthetic seeds with both terms (R below its detection
        // level) K had been dropped 66 times.
        constexpr int kK = 1 << 3, kR = 1 << 4;
        if ((drop & kK) && !(drop & kR) && (allowed & kR)) {
            const int swapped = (drop & ~kK) | kR;
            const WeightedFit alt = fit_diagonal(X, v, e, eps, allowed & ~swapped);
            if (alt.fit.set != 0 && (alt.fit.set & kK) && alt.chi2 - wf.chi2 < 4.0)
                drop = swapped;
        }
        if (drop == 0 || drop == allowed)
            break;
        for (int k = 0; k < kTerms; ++k)
            if ((drop & (1 << k)) && std::isfinite(sd2[k]))
                out.upper[k] = std::sqrt(wf.coef[k] + 2.0 * sd2[k]);
        double eps_next = 0.0;
        const WeightedFit next = fit_terms(allowed & ~drop, eps_next);
        if (next.fit.set == 0)
            break;
        allowed &= ~drop;
        wf = next;
        eps = eps_next;
        sd2 = squared_sds(wf);
    }
    // The sd of a kept long-tau term (B, K, R) comes from the fit with every
    // applicable term free (at the kept terms' estimates; the larger of the
    // two): a term dropped as unresolved may still be in the data, and a sd
    // conditional on its being exactly zero is too small where the data are
    // few and noisy, at the longest taus: a rate ramp below its detection
    // level trades off with K there. Over 300 synthetic seeds K's intervals
    // covered the truth 60.7 % of the time with the conditional sd, 64.7 %
    // with this, B 64.3 -> 65.7 %. Q and N, fitted at the short taus where
    // the EDF is large, keep the conditional sd (freeing all terms changed
    // neither on synthetic data, but doubled N's sd on real gyros, where an
    // unresolved Q beside N is bounded far tighter than the linear sd says).
    for (int k = 2; k < kTerms; ++k)
        if (allowed & (1 << k)) {
            const double free_all = sd_of_squared(wf, applicable, k);
            if (std::isfinite(free_all))
                sd2[k] = std::max(sd2[k], free_all);
        }
    out.model_error = eps;
    out.dof = dof_of(wf);
    // Goodness of fit with the EDF-based variances alone (what the data's
    // own error bars say of the model).
    {
        double chi2 = 0.0;
        for (Eigen::Index r = 0; r < rows; ++r) {
            const double m = std::max(wf.model[r], 1e-300);
            chi2 += (v[r] - m) * (v[r] - m) / (2.0 * m * m / e[r]);
        }
        out.chi2_per_dof = out.dof > 0 ? chi2 / out.dof : kNaN;
    }
    for (int k = 0; k < kTerms; ++k) {
        const double c2 = wf.coef[k];
        out.terms.found[k] = response.applies[static_cast<std::size_t>(k)];
        if (!out.terms.found[k]) {
            out.terms.value[k] = kNaN;
            continue;
        }
        out.terms.value[k] = std::sqrt(c2);
        // Delta method, sd(sqrt(c)) = sd(c) / (2 sqrt(c)); at c = 0 sqrt(sd(c)).
        out.terms.sigma[k] = c2 > 0 ? sd2[k] / (2.0 * std::sqrt(c2)) : std::sqrt(sd2[k]);
    }
    // One record cannot tell a rate ramp from the trend its own rate random
    // walk happens to take: the least-squares slope of a Wiener process of
    // intensity K^2 over a record of T s has variance 6 K^2 / (5 T) (from
    // Var = (12/T^3)^2 int int (s-T/2)(t-T/2) K^2 min(s,t) ds dt; checked by
    // simulation to 0.3 %). That much is added to R's variance.
    // K as large as the record allows: value + sigma, or its bound where the
    // fit held K at zero (the ramp then carries the walk's trend).
    double k_upper = out.terms.value[3] + out.terms.sigma[3];
    if (!(allowed & (1 << 3)) && std::isfinite(out.upper[3]))
        k_upper = std::max(k_upper, out.upper[3]);
    if (record_s > 0 && std::isfinite(k_upper) && std::isfinite(out.terms.sigma[4])) {
        const double add = 1.2 * k_upper * k_upper / record_s;
        out.terms.sigma[4] = std::sqrt(out.terms.sigma[4] * out.terms.sigma[4] + add);
        sd2[4] = std::sqrt(sd2[4] * sd2[4] + 4.0 * wf.coef[4] * add + add * add);
    }
    for (int k = 0; k < kTerms; ++k) {
        if (!response.applies[static_cast<std::size_t>(k)])
            continue;
        out.resolved[k] = (allowed & (1 << k)) && is_resolved(wf, sd2, k);
        if (out.resolved[k]) {
            out.upper[k] = kNaN;
            continue;
        }
        if ((allowed & (1 << k)) && std::isfinite(sd2[k]))
            out.upper[k] = std::sqrt(wf.coef[k] + 2.0 * sd2[k]);
        if (!std::isfinite(out.upper[k])) {
            // No sd: the lowest of the term's asymptotes through the upper
            // interval bounds of the data.
            for (std::size_t i : use)
                if (std::isfinite(ci_high[i]) && ci_high[i] > 0) {
                    const double bound = ci_high[i] / std::sqrt(response.at(k, tau[i]));
                    out.upper[k] = std::isfinite(out.upper[k]) ? std::min(out.upper[k], bound) : bound;
                }
        }
    }
    // The fitted curve at every input tau, and how far it is from the data.
    std::vector<double> rel;
    double worst = 1.0;
    for (std::size_t i = 0; i < tau.size(); ++i) {
        if (!(tau[i] > 0.0))
            continue;
        double m = 0.0;
        for (int k = 0; k < kTerms; ++k)
            m += wf.coef[k] * response.at(k, tau[i]);
        out.model_dev[i] = std::sqrt(m);
        if (dev[i] > 0.0 && std::isfinite(edf[i]) && edf[i] >= kReliableEdf) {
            const double ratio = out.model_dev[i] / dev[i];
            rel.push_back(std::abs(ratio - 1.0));
            worst = std::max(worst, std::max(ratio, 1.0 / ratio));
        }
    }
    if (!rel.empty()) {
        std::sort(rel.begin(), rel.end());
        const std::size_t h = rel.size() / 2;
        out.median_rel_error = rel.size() % 2 ? rel[h] : 0.5 * (rel[h - 1] + rel[h]);
        out.worst_ratio = worst;
    }
    return out;
}

NoiseTerms slope_noise_terms(const std::vector<double> &tau_all, const std::vector<double> &dev_all,
                             const std::vector<double> &edf, const std::vector<double> &ci_low_all,
                             const std::vector<double> &ci_high_all, const TermResponse &response)
{
    NoiseTerms out;
    out.sigma.fill(kNaN);
    // Only the points reliable enough to carry a term, in increasing tau.
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < tau_all.size(); ++i)
        if (edf[i] >= kTermMinEdf && dev_all[i] > 0.0)
            keep.push_back(i);
    std::sort(keep.begin(), keep.end(), [&](std::size_t i, std::size_t j) { return tau_all[i] < tau_all[j]; });
    std::vector<double> tau, dev, ci_low, ci_high;
    for (std::size_t i : keep) {
        tau.push_back(tau_all[i]);
        dev.push_back(dev_all[i]);
        ci_low.push_back(ci_low_all[i]);
        ci_high.push_back(ci_high_all[i]);
    }
    const std::size_t n = tau.size();
    if (n < 2)
        return out;
    // Local slope at point i: centred where possible.
    std::vector<double> slope(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t a = i == 0 ? 0 : i - 1, c = i + 1 < n ? i + 1 : i;
        slope[i] = (std::log(dev[c]) - std::log(dev[a])) / (std::log(tau[c]) - std::log(tau[a]));
    }
    // The floor of the curve, found as the datasheet reading finds it (the
    // first interior minimum that is the lowest from half its tau to four
    // times it; not merely the lowest point, which on a record whose curve
    // dips again at its last taus is an end point). It carries B and splits
    // the curve: the white-noise line is read before it, the random walk and
    // the ramp after it, quantization only in the leading run of points
    // steeper than -3/4 (in the Allan family; the statistic's own slopes
    // otherwise). Without these regions a long tail that happens to fall at
    // slope -1 read as Q = 9 deg on a gyro whose quantization is 1e-4 deg.
    const BiasInstability floor =
        bias_instability_from_floor(tau, dev, std::vector<double>(n, kReliableEdf), ci_low, ci_high, response);
    std::size_t floor_at = n;
    if (floor.resolved)
        for (std::size_t i = 0; i < n; ++i)
            if (tau[i] == floor.tau)
                floor_at = i;
    const double q_slope = response.power[0] / 2.0, n_slope = response.power[1] / 2.0;
    std::size_t leading_q = 0; // points 0..leading_q-1: steeper than halfway from N's slope to Q's
    while (leading_q < n && slope[leading_q] < 0.5 * (q_slope + n_slope))
        ++leading_q;
    std::size_t global_min = 0;
    for (std::size_t i = 1; i < n; ++i)
        if (dev[i] < dev[global_min])
            global_min = i;
    const std::size_t split = floor_at < n ? floor_at : global_min;
    for (int k = 0; k < 5; ++k) {
        if (!response.applies[static_cast<std::size_t>(k)])
            continue;
        const double target = response.power[static_cast<std::size_t>(k)] / 2.0;
        std::size_t lo = 0, hi = n; // region searched: [lo, hi)
        if (k == 0)
            hi = leading_q;
        else if (k == 1)
            hi = split;
        else if (k >= 3)
            lo = split + 1;
        std::size_t best = n;
        double best_gap = 0.25;
        for (std::size_t i = lo; i < hi; ++i) {
            const double gap = std::abs(slope[i] - target);
            if (gap <= best_gap) {
                best_gap = gap;
                best = i;
            }
        }
        if (k == 2)
            best = floor_at;
        if (best == n)
            continue;
        // The asymptote through the point: dev = sqrt(response) * term.
        const double v = dev[best] / std::sqrt(response.at(k, tau[best]));
        if (!std::isfinite(v))
            continue;
        out.value[k] = v;
        const double rel = (ci_high[best] - ci_low[best]) / (2.0 * dev[best]);
        out.sigma[k] = std::isfinite(rel) ? v * rel : kNaN;
        out.found[k] = true;
    }
    return out;
}

} // namespace gyrf::core
