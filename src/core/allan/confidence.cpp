#include "allan/confidence.hpp"

#include "util/error.hpp"
#include "util/hot_loops.hpp"

#include <boost/math/distributions/chi_squared.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>
#include <string>

namespace gyrf::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Greenhall & Riley (2004), eq. (7): the generalised autocovariance kernel of
// power-law noise of exponent alpha (here alpha may reach +4 through eq. 8's
// F = infinity limit, which uses sw(t, alpha + 2)).
double sw(double t, int alpha)
{
    // Integer powers as products: std::pow's general path was a third of a
    // short record's analysis (this kernel is evaluated thousands of times
    // per analysis by the EDFs and the estimates' correlations).
    const double a = std::abs(t), a2 = a * a, a4 = a2 * a2;
    switch (alpha) {
    case 2: return -a;
    case 1: return t == 0.0 ? 0.0 : a2 * std::log(a);
    case 0: return a2 * a;
    case -1: return t == 0.0 ? 0.0 : a4 * std::log(a);
    case -2: return a4 * a;
    case -3: return t == 0.0 ? 0.0 : a4 * a2 * std::log(a);
    case -4: return a4 * a2 * a;
    default: break;
    }
    fail(ErrorKind::invalid_argument, "noise exponent out of range: " + std::to_string(alpha));
}

// Eq. (8): response through the averaging filter of factor F (F = inf: none).
double sx(double t, double F, int alpha)
{
    if (std::isinf(F))
        return sw(t, alpha + 2);
    return F * F * (2.0 * sw(t, alpha) - sw(t - 1.0 / F, alpha) - sw(t + 1.0 / F, alpha));
}

// Eq. (9): d-th difference, binomial weights.
double sz(double t, double F, int alpha, int d)
{
    static const double w1[] = {2, -1}, w2[] = {6, -4, 1}, w3[] = {20, -15, 6, -1};
    const double *w = d == 1 ? w1 : d == 2 ? w2 : w3;
    double s = w[0] * sx(t, F, alpha);
    for (int k = 1; k <= d; ++k)
        s += w[k] * (sx(t - k, F, alpha) + sx(t + k, F, alpha));
    return s;
}

// Eq. (10).
double basic_sum(double J, double M, double S, double F, int alpha, int d)
{
    double s = std::pow(sz(0.0, F, alpha, d), 2) + (1.0 - J / M) * std::pow(sz(J / S, F, alpha, d), 2);
    for (int j = 1; j < static_cast<int>(J); ++j)
        s += 2.0 * (1.0 - j / M) * std::pow(sz(j / S, F, alpha, d), 2);
    return s;
}

// Tables 1-3 of Greenhall & Riley (2004): (a0, a1) for large r, per alpha
// (+2..-4, row) and d (1..3, column); NaN where the case does not exist.
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
struct Pair {
    double a0, a1;
};
const Pair kTable1[7][3] = { // modified variances
    {{2.0 / 3, 1.0 / 3}, {7.0 / 9, 0.5}, {22.0 / 25, 2.0 / 3}},
    {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},
    {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},
    {{kNaN, kNaN}, {1.048, 0.534}, {1.180, 0.816}},
    {{kNaN, kNaN}, {1.302, 0.535}, {1.175, 0.777}},
    {{kNaN, kNaN}, {kNaN, kNaN}, {1.194, 0.703}},
    {{kNaN, kNaN}, {kNaN, kNaN}, {1.489, 0.702}},
};
const Pair kTable2[7][3] = { // unmodified variances
    {{1.5, 0.5}, {35.0 / 18, 1.0}, {231.0 / 100, 1.5}},
    {{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}},
    {{2.0 / 3, 1.0 / 6}, {2.0 / 3, 1.0 / 3}, {7.0 / 9, 0.5}},
    {{kNaN, kNaN}, {0.852, 0.375}, {0.997, 0.617}},
    {{kNaN, kNaN}, {1.079, 0.368}, {1.033, 0.607}},
    {{kNaN, kNaN}, {kNaN, kNaN}, {1.053, 0.553}},
    {{kNaN, kNaN}, {kNaN, kNaN}, {1.302, 0.535}},
};
const Pair kTable3[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}}; // alpha = 1, unmodified

double inverse_edf_from_sum(double J, double M, double S, double F, int alpha, int d)
{
    return basic_sum(J, M, S, F, alpha, d) / (std::pow(sz(0.0, F, alpha, d), 2) * M);
}

// The sizes of Greenhall & Riley's (2004) section 4 for a variance of
// difference order d at averaging factor m on N angle samples: the filter
// factor F, the lag step S, the number of terms M, the exact-sum length J.
struct GreenhallSizes {
    double F, S, M, J;
    static constexpr double J_max = 100.0;
};

GreenhallSizes greenhall_sizes(int d, double m, double N, bool overlapping, bool modified)
{
    GreenhallSizes g{};
    g.F = modified ? 1.0 : m;
    g.S = overlapping ? m : 1.0;
    const double L = m / g.F + m * d;
    if (N < L)
        fail(ErrorKind::invalid_argument, "averaging factor too large for the series");
    g.M = 1.0 + std::floor(g.S * (N - L) / m);
    g.J = std::min(g.M, (d + 1) * g.S);
    return g;
}

// Greenhall & Riley (2004), section 4 ("the algorithm"): cases by variance
// type and alpha, with the J <= J_max exact sum and the large-r tables.
double greenhall_edf(int alpha, int d, double m, double N, bool overlapping, bool modified)
{
    if (!(alpha + 2 * d > 1))
        fail(ErrorKind::invalid_argument, "EDF undefined for alpha + 2d <= 1");
    const GreenhallSizes g = greenhall_sizes(d, m, N, overlapping, modified);
    const double S = g.S, M = g.M, J = g.J, J_max = GreenhallSizes::J_max;
    const double r = M / S;
    const int row = 2 - alpha;
    double inv = 0.0;
    if (modified) {
        if (J <= J_max)
            inv = inverse_edf_from_sum(J, M, S, 1.0, alpha, d);
        else if (r > d + 1) {
            const Pair p = kTable1[row][d - 1];
            inv = (1.0 / r) * (p.a0 - p.a1 / r);
        } else
            inv = inverse_edf_from_sum(J_max, J_max, J_max / r, 1.0, alpha, d);
    } else if (alpha <= 0) {
        if (J <= J_max) {
            const double mp = m * (d + 1) <= J_max ? m : kInf;
            inv = inverse_edf_from_sum(J, M, S, mp, alpha, d);
        } else if (r > d + 1) {
            const Pair p = kTable2[row][d - 1];
            inv = (1.0 / r) * (p.a0 - p.a1 / r);
        } else
            inv = inverse_edf_from_sum(J_max, J_max, J_max / r, kInf, alpha, d);
    } else if (alpha == 1) {
        if (J <= J_max)
            inv = inverse_edf_from_sum(J, M, S, m, 1, d);
        else if (r > d + 1) {
            const Pair p = kTable2[row][d - 1];
            const Pair b = kTable3[d - 1];
            inv = (p.a0 - p.a1 / r) / (std::pow(b.a0 + b.a1 * std::log(m), 2) * r);
        } else {
            const Pair b = kTable3[d - 1];
            const double mp = J_max / r;
            inv = basic_sum(J_max, J_max, mp, mp, 1, d) / (std::pow(b.a0 + b.a1 * std::log(m), 2) * J_max);
        }
    } else { // alpha == 2, unmodified
        const double K = std::ceil(r);
        if (K <= d) {
            // Short-series case of the paper's eq. (16) is not tabulated here:
            // fall back to the exact sum, which is valid for every J.
            inv = inverse_edf_from_sum(J, M, S, m, 2, d);
        } else {
            // a0 = C(4d, 2d) / C(2d, d)^2, a1 = d/2.
            auto binom = [](int nn, int k) {
                double b = 1.0;
                for (int i = 1; i <= k; ++i)
                    b = b * (nn - k + i) / i;
                return b;
            };
            const double a0 = binom(4 * d, 2 * d) / std::pow(binom(2 * d, d), 2);
            inv = (1.0 / M) * (a0 - (d / 2.0) / r);
        }
    }
    if (!(inv > 0.0) || !std::isfinite(inv))
        fail(ErrorKind::numerical, "EDF computation failed");
    return 1.0 / inv;
}

// NIST SP 1065 Table 5 (simple approximations, Stein 1985) for N angle samples.
double simple_edf(int alpha, double m, double N)
{
    switch (alpha) {
    case 2: return (N + 1) * (N - 2 * m) / (2 * (N - m));
    case 1: return std::exp(std::sqrt(std::log((N - 1) / (2 * m)) * std::log((2 * m + 1) * (N - 1) / 4)));
    case 0: return (3 * (N - 1) / (2 * m) - 2 * (N - 2) / N) * (4 * m * m) / (4 * m * m + 5);
    case -1: return m == 1 ? 2 * (N - 2) / (2.3 * N - 4.9) : 5 * N * N / (4 * m * (N + 3 * m));
    case -2: return (N - 2) / (m * std::pow(N - 3, 2)) * (std::pow(N - 1, 2) - 3 * m * (N - 1) + 4 * m * m);
    default: break;
    }
    return N - 1;
}

} // namespace

double equivalent_dof(AllanStat stat, int alpha, std::size_t m_, std::size_t N_)
{
    if (alpha < -2 || alpha > 2)
        fail(ErrorKind::invalid_argument, "noise exponent alpha must be in -2..2, got " + std::to_string(alpha));
    const double m = static_cast<double>(m_), N = static_cast<double>(N_);
    const AllanStatInfo &info = allan_stat_info(stat);
    if (info.edf.greenhall)
        return greenhall_edf(alpha, info.difference_order, m, N, info.edf.overlapping, info.edf.modified);
    // SP 1065's line for this noise type; where it has none (TOTDEV with PM
    // noise) the Table 5 simple forms (Stable32 uses a method of its own
    // there: up to 5 % apart in EDF at the largest taus).
    const double *bc = info.edf.line[2 - alpha];
    if (bc[0] > 0.0)
        return bc[0] * N / m - bc[1];
    return simple_edf(alpha, m, N);
}

// The correlation of the estimation errors that two independent power-law
// components of one series put into the same variance estimate: with the
// generalised autocovariance of each component's d-th differences, z_a(t) and
// z_b(t) (Greenhall & Riley 2004, eqs. 7-9, as equivalent_dof evaluates them),
// the variance of the estimate of a mixture is
//   sum_a sum_b s_a s_b kappa_ab * 2 / sqrt(edf_a edf_b),
// s the shares of the variance and kappa_ab = sum_j w_j z_a z_b / sqrt(sum_j
// w_j z_a^2 sum_j w_j z_b^2), w_j the weights of eq. (10). Where eq. (10) is
// summed exactly (J <= 100) so is this; beyond, the sums over j become S times
// integrals over t in [-(d+1), d+1] (Simpson on 32 panels per unit, the kernels
// being smooth between the integers), except for white PM in an unmodified
// variance, whose kernel lives on the lattice t = 0, +-1, .., +-d only. The
// flicker-PM kernel of an unmodified variance has no such form: kappa = 1
// there, the upper bound (Cauchy-Schwarz), which is what taking the sd of the
// mixture as the share-weighted sum of the components' sds assumes.
namespace {
double kernel_correlation_uncached(AllanStat stat, int alpha_a, int alpha_b, std::size_t m_, std::size_t N_);

// The kernel correlations already computed in this process, by (statistic,
// noise types, m, N): a lot of thousands of records of one length, or a
// monitor re-reading the same window, asks for the same few hundred; each
// costs thousands of kernel evaluations (about a quarter of a short record's
// analysis). Bounded: emptied when it reaches kMemoSize entries.
struct CorrelationMemo {
    static constexpr std::size_t kMemoSize = 1u << 16;
    std::mutex lock;
    std::map<std::tuple<int, int, int, std::size_t, std::size_t>, double> values;
};
CorrelationMemo &correlation_memo()
{
    static CorrelationMemo memo;
    return memo;
}
} // namespace

double kernel_correlation(AllanStat stat, int alpha_a, int alpha_b, std::size_t m_, std::size_t N_)
{
    for (int a : {alpha_a, alpha_b})
        if (a < -2 || a > 2)
            fail(ErrorKind::invalid_argument, "noise exponent alpha must be in -2..2, got " + std::to_string(a));
    if (alpha_a == alpha_b)
        return 1.0;
    const auto full_key = std::make_tuple(static_cast<int>(stat), alpha_a, alpha_b, m_, N_);
    CorrelationMemo &memo = correlation_memo();
    {
        const std::lock_guard<std::mutex> hold(memo.lock);
        if (const auto it = memo.values.find(full_key); it != memo.values.end())
            return it->second;
    }
    const double kappa = kernel_correlation_uncached(stat, alpha_a, alpha_b, m_, N_);
    const std::lock_guard<std::mutex> hold(memo.lock);
    if (memo.values.size() >= CorrelationMemo::kMemoSize)
        memo.values.clear();
    memo.values.emplace(full_key, kappa);
    return kappa;
}

namespace {
double kernel_correlation_uncached(AllanStat stat, int alpha_a, int alpha_b, std::size_t m_, std::size_t N_)
{
    const AllanStatInfo &info = allan_stat_info(stat);
    // TOTDEV's EDF comes from SP 1065's lines, not from these kernels: its
    // components are taken to decorrelate as in the overlapping Allan
    // variance it extends.
    const bool greenhall = info.edf.greenhall;
    const int d = greenhall ? info.difference_order : 2;
    const bool modified = greenhall && info.edf.modified;
    const bool overlapping = !greenhall || info.edf.overlapping;
    const double m = static_cast<double>(m_), N = static_cast<double>(N_);
    const GreenhallSizes g = greenhall_sizes(d, m, N, overlapping, modified);
    const double F = g.F, S = g.S, M = g.M, J = g.J, J_max = GreenhallSizes::J_max;
    if (J <= J_max) {
        // Eq. (10)'s own sum, each component with the F its EDF uses.
        auto F_of = [&](int alpha) { return modified || alpha >= 1 || m * (d + 1) <= J_max ? F : kInf; };
        // Each kernel over its value at 0 (the kernels' signs differ by type).
        auto sum = [&](int a, int b) {
            const double Fa = F_of(a), Fb = F_of(b);
            const double za = sz(0.0, Fa, a, d), zb = sz(0.0, Fb, b, d);
            auto term = [&](double t) { return sz(t, Fa, a, d) / za * (sz(t, Fb, b, d) / zb); };
            double s = term(0.0) + (1.0 - J / M) * term(J / S);
            for (int j = 1; j < static_cast<int>(J); ++j)
                s += 2.0 * (1.0 - j / M) * term(j / S);
            return s;
        };
        const double saa = sum(alpha_a, alpha_a), sbb = sum(alpha_b, alpha_b);
        return saa > 0 && sbb > 0 ? std::clamp(sum(alpha_a, alpha_b) / std::sqrt(saa * sbb), -1.0, 1.0) : 1.0;
    }
    const bool lattice_a = !modified && alpha_a == 2, lattice_b = !modified && alpha_b == 2;
    if ((!modified && (alpha_a == 1 || alpha_b == 1)))
        return 1.0;
    const double r = M / S;
    const double T = std::min(r, static_cast<double>(d + 1));
    const double Fs = modified ? 1.0 : kInf;
    // Integral over [-T, T] of (1 - |t|/r) f(t) for an even f.
    auto integral = [&](auto f) {
        const int panels = 32 * (d + 1); // even
        const double h = T / panels;
        double s = f(0.0) + (1.0 - T / r) * f(T);
        for (int i = 1; i < panels; ++i) {
            const double t = i * h;
            s += (i % 2 ? 4.0 : 2.0) * (1.0 - t / r) * f(t);
        }
        return 2.0 * s * h / 3.0;
    };
    if (lattice_a || lattice_b) {
        // White PM on its lattice against a smooth kernel (the pair of two
        // lattice kernels is one type: kappa = 1 above).
        const int lat = lattice_a ? alpha_a : alpha_b, smooth = lattice_a ? alpha_b : alpha_a;
        const double zl0 = sz(0.0, m, lat, d), zs0 = sz(0.0, Fs, smooth, d);
        double cross = 0.0, self_lat = 0.0;
        for (int k = -d; k <= d; ++k) {
            const double w = 1.0 - std::abs(k) / r;
            if (w <= 0)
                continue;
            const double zl = sz(k, m, lat, d) / zl0;
            cross += w * zl * sz(k, Fs, smooth, d) / zs0;
            self_lat += w * zl * zl;
        }
        const double self_smooth = S * integral([&](double t) { return std::pow(sz(t, Fs, smooth, d) / zs0, 2); });
        return self_lat > 0 && self_smooth > 0 ? std::clamp(cross / std::sqrt(self_lat * self_smooth), -1.0, 1.0)
                                                : 1.0;
    }
    const double sign = sz(0.0, Fs, alpha_a, d) * sz(0.0, Fs, alpha_b, d) > 0 ? 1.0 : -1.0;
    const double ab = sign * integral([&](double t) { return sz(t, Fs, alpha_a, d) * sz(t, Fs, alpha_b, d); });
    const double aa = integral([&](double t) { return std::pow(sz(t, Fs, alpha_a, d), 2); });
    const double bb = integral([&](double t) { return std::pow(sz(t, Fs, alpha_b, d), 2); });
    return aa > 0 && bb > 0 ? std::clamp(ab / std::sqrt(aa * bb), -1.0, 1.0) : 1.0;
}
} // namespace

void chi2_interval(double dev, double edf, double level, double &low, double &high)
{
    // In double throughout (Boost's default promotes to long double: 3.4x
    // the time, quantiles within 1e-15 relative of these).
    using InDouble = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
    const boost::math::chi_squared_distribution<double, InDouble> chi2(edf);
    const double tail = 0.5 * (1.0 - level);
    const double q_lo = boost::math::quantile(chi2, tail);
    const double q_hi = boost::math::quantile(boost::math::complement(chi2, tail));
    low = dev * std::sqrt(edf / q_hi);
    high = dev * std::sqrt(edf / q_lo);
}

namespace {

// The lag-1 autocorrelation of the d-th difference of the residuals of a
// least-squares quadratic (in the index) through v_i = x[i m], i = 0..L-1:
// everything in streaming passes over the strided samples, no copy, so the
// identification costs a few reads of the series per tau instead of copies and
// an L-by-3 least-squares problem.

// The abscissa t = (i - c) / h from the index i as a double: a block's first
// index (exact) plus a 32-bit offset (exact), the same double as i converted
// whole, but one instruction per vector (AVX2 converts no 64-bit integer;
// that emulation was a third of the identification's time). The contiguous
// series (m = 1, the costliest) has loops of their own, without the strided
// index arithmetic.
constexpr std::size_t kIndexBlock = std::size_t{1} << 20;

// sum v, sum t v, sum t^2 v over v_i = x[i m], t_i = (i - c) / h: one of the hot
// loops (util/hot_loops.hpp).
GYRF_HOT_CLONES
void data_moments(const double *x, std::size_t m, std::size_t L, double c, double inv_h, double &r0, double &r1,
                  double &r2)
{
    double s0 = 0, s1 = 0, s2 = 0;
    for (std::size_t b = 0; b < L; b += kIndexBlock) {
        const auto len = static_cast<std::int32_t>(std::min(kIndexBlock, L - b));
        const double first = static_cast<double>(b);
        const double *p = x + b * m;
        if (m == 1) {
#pragma omp simd reduction(+ : s0, s1, s2)
            for (std::int32_t j = 0; j < len; ++j) {
                const double t = ((first + static_cast<double>(j)) - c) * inv_h, v = p[j];
                s0 += v;
                s1 += t * v;
                s2 += t * t * v;
            }
        } else {
#pragma omp simd reduction(+ : s0, s1, s2)
            for (std::int32_t j = 0; j < len; ++j) {
                const double t = ((first + static_cast<double>(j)) - c) * inv_h;
                const double v = p[static_cast<std::size_t>(j) * m];
                s0 += v;
                s1 += t * v;
                s2 += t * t * v;
            }
        }
    }
    r0 = s0;
    r1 = s1;
    r2 = s2;
}

// r[j] = x[(i0 + j) m] - (c0 + t (c1 + t c2)), t = (i0 + j - c) / h, j < n
// (n < 2^31).
GYRF_HOT_CLONES
void residual_block(const double *x, std::size_t m, std::size_t i0, std::size_t n, double c, double inv_h,
                    double c0, double c1, double c2, double *r)
{
    const double first = static_cast<double>(i0);
    const double *p = x + i0 * m;
    const auto len = static_cast<std::int32_t>(n);
    if (m == 1) {
#pragma omp simd
        for (std::int32_t j = 0; j < len; ++j) {
            const double t = ((first + static_cast<double>(j)) - c) * inv_h;
            r[j] = p[j] - (c0 + t * (c1 + t * c2));
        }
        return;
    }
#pragma omp simd
    for (std::int32_t j = 0; j < len; ++j) {
        const double t = ((first + static_cast<double>(j)) - c) * inv_h;
        r[j] = p[static_cast<std::size_t>(j) * m] - (c0 + t * (c1 + t * c2));
    }
}

// Running sums of v_j = (d-th difference of r starting at j): sum and sum of
// squares over j < len, and sum v_j v_{j+1} over j < pairs (pairs <= len; r
// must hold len + d + (pairs == len) values).
GYRF_HOT_CLONES
void difference_sums(const double *r, int d, std::size_t len, std::size_t pairs, double &sum, double &sumsq,
                     double &cross)
{
    double s = 0, q = 0, x = 0;
    switch (d) {
    case 0:
#pragma omp simd reduction(+ : s, q)
        for (std::size_t j = 0; j < len; ++j) {
            s += r[j];
            q += r[j] * r[j];
        }
#pragma omp simd reduction(+ : x)
        for (std::size_t j = 0; j < pairs; ++j)
            x += r[j] * r[j + 1];
        break;
    case 1:
#pragma omp simd reduction(+ : s, q)
        for (std::size_t j = 0; j < len; ++j) {
            const double v = r[j + 1] - r[j];
            s += v;
            q += v * v;
        }
#pragma omp simd reduction(+ : x)
        for (std::size_t j = 0; j < pairs; ++j)
            x += (r[j + 1] - r[j]) * (r[j + 2] - r[j + 1]);
        break;
    case 2:
#pragma omp simd reduction(+ : s, q)
        for (std::size_t j = 0; j < len; ++j) {
            const double v = r[j + 2] - 2.0 * r[j + 1] + r[j];
            s += v;
            q += v * v;
        }
#pragma omp simd reduction(+ : x)
        for (std::size_t j = 0; j < pairs; ++j)
            x += (r[j + 2] - 2.0 * r[j + 1] + r[j]) * (r[j + 3] - 2.0 * r[j + 2] + r[j + 1]);
        break;
    default:
#pragma omp simd reduction(+ : s, q)
        for (std::size_t j = 0; j < len; ++j) {
            const double v = r[j + 3] - 3.0 * r[j + 2] + 3.0 * r[j + 1] - r[j];
            s += v;
            q += v * v;
        }
#pragma omp simd reduction(+ : x)
        for (std::size_t j = 0; j < pairs; ++j)
            x += (r[j + 3] - 3.0 * r[j + 2] + 3.0 * r[j + 1] - r[j]) *
                 (r[j + 4] - 3.0 * r[j + 3] + 3.0 * r[j + 2] - r[j + 1]);
        break;
    }
    sum += s;
    sumsq += q;
    cross += x;
}

class DecimatedResiduals {
public:
    DecimatedResiduals(const AngleSeries &x, std::size_t m) : x_(x.data()), m_(m), L_((x.size() + m - 1) / m)
    {
        // Centred, scaled abscissa t_i = (i - c) / h keeps the 3x3 normal
        // equations well conditioned; its power sums have closed forms
        // (sum t = sum t^3 = 0 by symmetry, sum (i - c)^2 = L (L^2 - 1) / 12,
        // sum (i - c)^4 = L (L^2 - 1)(3 L^2 - 7) / 240), so only the three data
        // moments need a pass.
        const double L = static_cast<double>(L_);
        c_ = 0.5 * (L - 1.0);
        const double h = std::max(1.0, c_);
        inv_h_ = 1.0 / h;
        const double s2 = L * (L * L - 1.0) / 12.0 / (h * h);
        const double s4 = L * (L * L - 1.0) * (3.0 * L * L - 7.0) / 240.0 / (h * h * h * h);
        double r0 = 0, r1 = 0, r2 = 0;
        data_moments(x_, m_, L_, c_, inv_h_, r0, r1, r2);
        Eigen::Matrix3d G;
        G << L, 0.0, s2, 0.0, s2, 0.0, s2, 0.0, s4;
        coef_ = G.ldlt().solve(Eigen::Vector3d(r0, r1, r2));
    }
    std::size_t size() const { return L_; }

    // Lag-1 autocorrelations (Riley & Greenhall 2004, eq. 2) of the residuals
    // and of their differences up to order dmax, from running sums in one pass:
    // each residual is computed once and the differences are carried along.
    std::array<double, 4> lag1_of_differences(int dmax) const
    {
        return dmax == 2 ? lag1_impl<2>() : dmax == 3 ? lag1_impl<3>() : dmax == 1 ? lag1_impl<1>() : lag1_impl<0>();
    }

private:
    template <int DMAX>
    std::array<double, 4> lag1_impl() const
    {
        // Residuals in blocks (vectorised), each block extended by DMAX + 1
        // values so differences and lag-1 products reach across the boundary.
        constexpr std::size_t kBlock = 2048;
        double buf[kBlock + 8];
        double sum[4] = {0, 0, 0, 0}, sumsq[4] = {0, 0, 0, 0}, cross[4] = {0, 0, 0, 0};
        double first[4] = {0, 0, 0, 0}, last[4] = {0, 0, 0, 0};
        for (std::size_t i0 = 0; i0 < L_; i0 += kBlock) {
            const std::size_t nr = std::min<std::size_t>(kBlock + DMAX + 1, L_ - i0);
            residual_block(x_, m_, i0, nr, c_, inv_h_, coef_[0], coef_[1], coef_[2], buf);
            for (std::size_t d = 0; d <= static_cast<std::size_t>(DMAX); ++d) {
                const std::size_t total = L_ - d; // length of the d-th difference
                if (i0 >= total)
                    continue;
                const std::size_t len = std::min<std::size_t>(kBlock, total - i0);
                const std::size_t pairs = (i0 + len < total) ? len : len - 1;
                difference_sums(buf, static_cast<int>(d), len, pairs, sum[d], sumsq[d], cross[d]);
                auto value_at = [&](std::size_t j) {
                    const double *r = buf + j;
                    switch (d) {
                    case 0: return r[0];
                    case 1: return r[1] - r[0];
                    case 2: return r[2] - 2.0 * r[1] + r[0];
                    default: return r[3] - 3.0 * r[2] + 3.0 * r[1] - r[0];
                    }
                };
                if (i0 == 0)
                    first[d] = value_at(0);
                last[d] = value_at(len - 1);
            }
        }
        std::array<double, 4> out{};
        for (int d = 0; d <= DMAX; ++d) {
            const double n = static_cast<double>(L_ - static_cast<std::size_t>(d)), mu = sum[d] / n;
            const double den = sumsq[d] - n * mu * mu;
            // sum_{i<n-1} (v_i - mu)(v_{i+1} - mu) = cross - mu (2 sum - first - last) + (n - 1) mu^2
            const double num = cross[d] - mu * (2.0 * sum[d] - first[d] - last[d]) + (n - 1.0) * mu * mu;
            out[static_cast<std::size_t>(d)] = den > 0.0 ? num / den : 0.0;
        }
        return out;
    }

    const double *x_;
    std::size_t m_, L_;
    double c_ = 0.0, inv_h_ = 1.0;
    Eigen::Vector3d coef_;
};

// Barnes' B1 bias function for M averaged points and exponent mu (SP 1065 section 5.6).
double b1_theory(double M, int mu)
{
    switch (mu) {
    case 2: return M * (M + 1.0) / 6.0;
    case 1: return M / 2.0;
    case 0: return M * std::log(M) / (2.0 * (M - 1.0) * std::log(2.0));
    case -1: return 1.0;
    case -2: return (M * M - 1.0) / (1.5 * M * (M - 1.0));
    default: break;
    }
    return M * (1.0 - std::pow(M, mu)) / (2.0 * (M - 1.0) * (1.0 - std::pow(2.0, mu)));
}

} // namespace

int identify_noise(const AngleSeries &x, std::size_t m, double tau0, bool hadamard, double avar_m)
{
    const int dmax = hadamard ? 3 : 2;
    // Decimate the angle series by m, remove a quadratic (frequency offset and
    // drift), then difference until the lag-1 ACF says the series is
    // stationary enough (delta < 0.25) or d_max is reached.
    const DecimatedResiduals dec(x, m);
    if (lag1_identifiable(x.size(), m)) {
        const std::array<double, 4> r1_of = dec.lag1_of_differences(dmax);
        for (int d = 0;; ++d) {
            const double r1 = r1_of[static_cast<std::size_t>(d)];
            const double rho = r1 / (1.0 + r1);
            if (rho < 0.25 || d >= dmax) {
                // alpha = 2 - 2 (rho + d), rounded to the nearest integer exponent.
                const int alpha = static_cast<int>(-std::round(2.0 * rho)) - 2 * d + 2;
                return std::max(-2, std::min(2, alpha));
            }
        }
    }
    // B1 ratio: standard variance of the m-averaged rate over the Allan variance,
    // compared with its theoretical value for each mu (alpha = -mu - 1 for
    // mu = -1..1; mu = -2 covers alpha = 1 and 2, which B1 cannot tell apart).
    const std::size_t M = (x.size() - 1) / m;
    if (M < 2 || !(avar_m > 0.0))
        return 0;
    std::vector<double> ybar(M);
    for (std::size_t k = 0; k < M; ++k)
        ybar[k] = (x[(k + 1) * m] - x[k * m]) / (static_cast<double>(m) * tau0);
    double mean = 0.0;
    for (double e : ybar)
        mean += e;
    mean /= static_cast<double>(M);
    double var = 0.0;
    for (double e : ybar)
        var += (e - mean) * (e - mean);
    var /= static_cast<double>(M - 1);
    const double b1 = var / avar_m;
    const double dM = static_cast<double>(M);
    // From mu = 1 (random-walk FM) down: pick the first whose boundary (geometric
    // mean of neighbouring theoretical values) the observed ratio exceeds.
    const int mus[] = {1, 0, -1, -2};
    const int alphas[] = {-2, -1, 0, 1};
    for (int k = 0; k < 3; ++k) {
        const double boundary = std::sqrt(b1_theory(dM, mus[k]) * b1_theory(dM, mus[k + 1]));
        if (b1 > boundary)
            return alphas[k];
    }
    return alphas[3];
}

} // namespace gyrf::core
