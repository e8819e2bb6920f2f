#include "ar/pretreat.hpp"

#include "util/distributions.hpp"
#include "util/error.hpp"
#include "util/two_halves.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

namespace gyrf::core {

void require_finite(const double *x, std::size_t n)
{
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(x[i]))
            fail(ErrorKind::bad_data, "sample " + std::to_string(i) + " is not finite (" +
                                          std::to_string(x[i]) + ")");
}

namespace {

// Median of v (reorders v). v non-empty.
double median_inplace(std::vector<double> &v)
{
    const std::size_t n = v.size();
    const std::size_t mid = n / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
    const double hi = v[mid];
    if (n % 2 == 1)
        return hi;
    const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
    return 0.5 * (lo + hi);
}

// Median and MAD of x[lo..hi), using scratch buffers.
void median_mad(const double *x, std::size_t count, std::vector<double> &scratch, double &med, double &mad)
{
    scratch.assign(x, x + count);
    med = median_inplace(scratch);
    for (std::size_t i = 0; i < count; ++i)
        scratch[i] = std::abs(x[i] - med);
    mad = median_inplace(scratch);
}

// The k-th smallest (0-based) of the union of two ascending sequences a(0..na)
// and b(0..nb), k < na + nb, by bisection on how many of the k + 1 smallest
// come from a: O(log min(na, nb)) instead of a merge of k steps.
template <typename A, typename B>
double kth_of_two(const A &a, std::size_t na, const B &b, std::size_t nb, std::size_t k)
{
    std::size_t lo = k + 1 > nb ? k + 1 - nb : 0, hi = std::min(k + 1, na);
    while (lo < hi) {
        const std::size_t i = lo + (hi - lo) / 2; // take i from a, k + 1 - i from b
        if (a(i) < b(k - i))                      // a(i) belongs among the k + 1 smallest
            lo = i + 1;
        else
            hi = i;
    }
    const std::size_t i = lo;
    if (i == 0)
        return b(k);
    if (i == k + 1)
        return a(k);
    return std::max(a(i - 1), b(k - i));
}
} // namespace

OutlierScan hampel_outliers(const std::vector<double> &x, std::size_t half_window, double threshold)
{
    constexpr double kMadToSigma = 1.4826; // 1 / Phi^-1(3/4), Hampel (1974)
    OutlierScan scan;
    const std::size_t n = x.size();
    if (n == 0)
        return scan;
    std::vector<double> scratch;
    scratch.reserve(half_window == 0 ? n : std::min(n, 2 * half_window + 1));
    double global_med = 0.0, global_mad = 0.0;
    median_mad(x.data(), n, scratch, global_med, global_mad);
    if (half_window == 0 || 2 * half_window + 1 >= n) {
        if (global_mad == 0.0)
            return scan; // more than half the samples equal: nothing is an outlier by this rule
        for (std::size_t i = 0; i < n; ++i)
            if (std::abs(x[i] - global_med) > threshold * kMadToSigma * global_mad) {
                scan.indices.push_back(i);
                scan.medians.push_back(global_med);
            }
        return scan;
    }
    // Sliding window kept sorted: each step erases the sample leaving and inserts
    // the one entering (O(w) moves of contiguous doubles, no allocation), the
    // median is read off directly and the MAD as an order statistic of the two
    // sorted runs of deviations below and above the median (kth_of_two). Much
    // faster than two nth_element calls per sample for w = 101, with identical
    // results. Long records are scanned as two halves of centres on two
    // threads, each with its own window: the same numbers, in the same order.
    auto scan_centres = [&](std::size_t from, std::size_t to, OutlierScan &out) {
        std::vector<double> window;
        window.reserve(2 * half_window + 2);
        std::size_t lo = from >= half_window ? from - half_window : 0, hi = lo; // window = x[lo, hi)
        for (std::size_t i = from; i < to; ++i) {
            const std::size_t want_lo = i >= half_window ? i - half_window : 0;
            const std::size_t want_hi = std::min(n, i + half_window + 1);
            for (; hi < want_hi; ++hi)
                window.insert(std::upper_bound(window.begin(), window.end(), x[hi]), x[hi]);
            for (; lo < want_lo; ++lo)
                window.erase(std::lower_bound(window.begin(), window.end(), x[lo]));
            const std::size_t w = window.size();
            const double med = (w % 2 == 1) ? window[w / 2] : 0.5 * (window[w / 2 - 1] + window[w / 2]);
            // Deviations: below the median, med - window[j] for j = b-1, b-2, ... (ascending);
            // from the median up, window[j] - med for j = b, b+1, ... (ascending).
            const std::size_t b = static_cast<std::size_t>(
                std::lower_bound(window.begin(), window.end(), med) - window.begin());
            auto below = [&](std::size_t j) { return med - window[b - 1 - j]; };
            auto above = [&](std::size_t j) { return window[b + j] - med; };
            const double dev = kth_of_two(below, b, above, w - b, w / 2);
            const double dev_prev = w % 2 == 1 ? 0.0 : kth_of_two(below, b, above, w - b, w / 2 - 1);
            double mad = (w % 2 == 1) ? dev : 0.5 * (dev_prev + dev);
            if (mad == 0.0)
                mad = global_mad;
            if (mad == 0.0)
                continue;
            if (std::abs(x[i] - med) > threshold * kMadToSigma * mad) {
                out.indices.push_back(i);
                out.medians.push_back(med);
            }
        }
    };
    if (n < (std::size_t{1} << 18)) {
        scan_centres(0, n, scan);
        return scan;
    }
    OutlierScan later;
    run_halves([&] { scan_centres(0, n / 2, scan); }, [&] { scan_centres(n / 2, n, later); });
    scan.indices.insert(scan.indices.end(), later.indices.begin(), later.indices.end());
    scan.medians.insert(scan.medians.end(), later.medians.begin(), later.medians.end());
    return scan;
}

Detrended detrend(std::vector<double> &x, int mode, double rate_hz)
{
    Detrended d;
    const std::size_t n = x.size();
    if (mode == 0 || n == 0)
        return d;
    // Two-pass mean: no cancellation from a large constant bias.
    double mean = 0.0;
    for (double v : x)
        mean += v;
    mean /= static_cast<double>(n);
    d.mean = mean;
    if (mode == 1) {
        for (double &v : x)
            v -= mean;
        return d;
    }
    // Least-squares line against centred time: slope = sum (t - tbar)(x - xbar) / sum (t - tbar)^2.
    const double tbar = 0.5 * static_cast<double>(n - 1);
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double dt = static_cast<double>(k) - tbar;
        sxy += dt * (x[k] - mean);
        sxx += dt * dt;
    }
    const double slope_per_sample = sxx > 0.0 ? sxy / sxx : 0.0;
    for (std::size_t k = 0; k < n; ++k)
        x[k] -= mean + slope_per_sample * (static_cast<double>(k) - tbar);
    d.slope = slope_per_sample * rate_hz;
    return d;
}

JarqueBera jarque_bera(const double *x, std::size_t n)
{
    JarqueBera jb;
    if (n < 2)
        return jb;
    double mean = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        mean += x[i];
    mean /= static_cast<double>(n);
    double m2 = 0.0, m3 = 0.0, m4 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double d = x[i] - mean;
        const double d2 = d * d;
        m2 += d2;
        m3 += d2 * d;
        m4 += d2 * d2;
    }
    const double dn = static_cast<double>(n);
    m2 /= dn;
    m3 /= dn;
    m4 /= dn;
    if (m2 <= 0.0) {
        jb.stat = std::nan("");
        jb.p = std::nan("");
        return jb;
    }
    const double skew = m3 / std::pow(m2, 1.5);
    const double kurt = m4 / (m2 * m2);
    jb.stat = dn / 6.0 * (skew * skew + 0.25 * (kurt - 3.0) * (kurt - 3.0));
    jb.p = chi2_survival(jb.stat, 2.0);
    return jb;
}

double mackinnon_p_constant(double tau)
{
    // MacKinnon, J.G. (1994), "Approximate asymptotic distribution functions for
    // unit-root and cointegration tests", J. Business & Economic Statistics 12,
    // Table 3 (N = 1, constant): p = Phi(g0 + g1 tau + g2 tau^2 [+ g3 tau^3]).
    // Constants as tabulated there (and carried by statsmodels' adfvalues.py).
    constexpr double kTauMax = 2.74, kTauMin = -18.83, kTauStar = -1.61;
    constexpr double kSmall[3] = {2.1659, 1.4412, 3.8269e-2};
    constexpr double kLarge[4] = {1.7339, 9.3202e-1, -1.2745e-1, -1.0368e-2};
    if (tau > kTauMax)
        return 1.0;
    if (tau < kTauMin)
        return 0.0;
    double poly;
    if (tau <= kTauStar)
        poly = kSmall[0] + tau * (kSmall[1] + tau * kSmall[2]);
    else
        poly = kLarge[0] + tau * (kLarge[1] + tau * (kLarge[2] + tau * kLarge[3]));
    return normal_cdf(poly);
}

namespace {

// Cross-products of the ADF regression of d_j = x_{j+1} - x_j on
// [1, x_j, d_{j-1}, ..., d_{j-L}] over rows j = first..nd-1 (nd = n - 1
// differences). Columns are lagged copies of one series, so the Gram matrix is
// Toeplitz up to edge terms: S(i+1,k+1) = S(i,k) + d_{first-1-i} d_{first-1-k}
// - d_{nd-1-i} d_{nd-1-k}. That gives it in O(n L + L^2) instead of O(n L^2),
// which matters for 1e6-sample records where L is about 120.
struct AdfGram {
    Eigen::MatrixXd G;  // (L+2) x (L+2): [1, x, d_1..d_L]
    Eigen::VectorXd Xy; // (L+2)
    double yy = 0.0;
    std::size_t m = 0;
};

AdfGram adf_gram(const double *x, const std::vector<double> &d, std::size_t L, std::size_t first)
{
    const std::size_t nd = d.size();
    AdfGram g;
    g.m = nd - first;
    const Eigen::Index q = static_cast<Eigen::Index>(L) + 2;
    g.G.setZero(q, q);
    g.Xy.setZero(q);
    // S(0, k): target d_j against d_{j-k}, k = 0..L, computed directly, with
    // the sums of x, x^2, d_{j-k} and x_j d_{j-k}: blocks of rows, each lag's
    // sums one vector loop over the block (in cache), the rows in two halves
    // on two threads for long records.
    struct Sums {
        std::vector<double> s0, d, xd;
        double x = 0.0, xx = 0.0;
    };
    auto sums_over = [&](std::size_t from, std::size_t to, Sums &s) {
        constexpr std::size_t kBlock = 2048;
        for (std::size_t j0 = from; j0 < to; j0 += kBlock) {
            const std::size_t len = std::min(kBlock, to - j0);
            const double *xb = x + j0, *db = d.data() + j0;
            double sx = 0.0, sxx = 0.0;
#pragma omp simd reduction(+ : sx, sxx)
            for (std::size_t t = 0; t < len; ++t) {
                sx += xb[t];
                sxx += xb[t] * xb[t];
            }
            s.x += sx;
            s.xx += sxx;
            for (std::size_t k = 0; k <= L; ++k) {
                const double *dk = d.data() + (j0 - k); // j0 >= first >= L >= k
                double a = 0.0, b = 0.0, c = 0.0;
#pragma omp simd reduction(+ : a, b, c)
                for (std::size_t t = 0; t < len; ++t) {
                    a += db[t] * dk[t];
                    b += dk[t];
                    c += xb[t] * dk[t];
                }
                s.s0[k] += a;
                s.d[k] += b;
                s.xd[k] += c;
            }
        }
    };
    const std::vector<double> zeros(L + 1, 0.0);
    Sums lo{zeros, zeros, zeros}, hi{zeros, zeros, zeros};
    const std::size_t rows = nd - first;
    if (rows >= (std::size_t{1} << 18)) {
        const std::size_t mid = first + rows / 2;
        run_halves([&] { sums_over(first, mid, lo); }, [&] { sums_over(mid, nd, hi); });
    } else {
        sums_over(first, nd, lo);
    }
    std::vector<double> S0(L + 1), sum_d(L + 1), sum_xd(L + 1);
    for (std::size_t k = 0; k <= L; ++k) {
        S0[k] = lo.s0[k] + hi.s0[k];
        sum_d[k] = lo.d[k] + hi.d[k];
        sum_xd[k] = lo.xd[k] + hi.xd[k];
    }
    const double sum_x = lo.x + hi.x, sum_xx = lo.xx + hi.xx;
    // S(i, k) for i, k in 0..L by the edge recursion from S(0, k).
    Eigen::MatrixXd S(L + 1, L + 1);
    for (std::size_t k = 0; k <= L; ++k)
        S(0, static_cast<Eigen::Index>(k)) = S(static_cast<Eigen::Index>(k), 0) = S0[k];
    for (std::size_t i = 0; i < L; ++i)
        for (std::size_t k = i; k < L; ++k) {
            const double v = S(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) +
                             d[first - 1 - i] * d[first - 1 - k] - d[nd - 1 - i] * d[nd - 1 - k];
            S(static_cast<Eigen::Index>(i + 1), static_cast<Eigen::Index>(k + 1)) = v;
            S(static_cast<Eigen::Index>(k + 1), static_cast<Eigen::Index>(i + 1)) = v;
        }
    g.G(0, 0) = static_cast<double>(g.m);
    g.G(0, 1) = g.G(1, 0) = sum_x;
    g.G(1, 1) = sum_xx;
    for (std::size_t i = 1; i <= L; ++i) {
        const Eigen::Index c = static_cast<Eigen::Index>(i) + 1;
        g.G(0, c) = g.G(c, 0) = sum_d[i];
        g.G(1, c) = g.G(c, 1) = sum_xd[i];
        for (std::size_t k = 1; k <= L; ++k)
            g.G(c, static_cast<Eigen::Index>(k) + 1) = S(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
    }
    g.Xy[0] = sum_d[0];
    g.Xy[1] = sum_xd[0];
    for (std::size_t i = 1; i <= L; ++i)
        g.Xy[static_cast<Eigen::Index>(i) + 1] = S0[i];
    g.yy = S0[0];
    return g;
}

} // namespace

AdfResult adf_test(const double *x, std::size_t n)
{
    if (n < 8)
        fail(ErrorKind::not_enough_data, "ADF test needs at least 8 samples, got " + std::to_string(n));
    // Lag bound of Schwert (1989), as statsmodels: ceil(12 (n/100)^(1/4)), at most n/2 - 2.
    long maxlag = static_cast<long>(std::ceil(12.0 * std::pow(static_cast<double>(n) / 100.0, 0.25)));
    maxlag = std::min(maxlag, static_cast<long>(n / 2) - 2);
    if (maxlag < 0)
        fail(ErrorKind::not_enough_data, "ADF test: series too short for any lag");
    const std::size_t L = static_cast<std::size_t>(maxlag);
    std::vector<double> d(n - 1);
    for (std::size_t j = 0; j + 1 < n; ++j)
        d[j] = x[j + 1] - x[j];

    // Lag selection: nested models [1, x, d_1..d_l], l = 0..L, on rows j = L..n-2.
    // One Cholesky factor of the full Gram matrix serves every nested model:
    // RSS_l = y'y - |z_{0..l+1}|^2 with z = L^{-1} X'y.
    std::size_t best = 0;
    {
        const AdfGram g = adf_gram(x, d, L, L);
        Eigen::LLT<Eigen::MatrixXd> llt(g.G);
        if (llt.info() != Eigen::Success)
            fail(ErrorKind::numerical, "ADF regression matrix is singular");
        const Eigen::VectorXd z = llt.matrixL().solve(g.Xy);
        const double m = static_cast<double>(g.m);
        double best_aic = 0.0;
        double explained = 0.0;
        for (std::size_t l = 0; l <= L; ++l) {
            const Eigen::Index cols = static_cast<Eigen::Index>(l) + 2;
            if (l == 0)
                explained = z[0] * z[0] + z[1] * z[1];
            else
                explained += z[cols - 1] * z[cols - 1];
            const double rss = std::max(g.yy - explained, 1e-300);
            // OLS AIC up to a constant common to every l: m ln(RSS/m) + 2 k.
            const double aic = m * std::log(rss / m) + 2.0 * static_cast<double>(cols);
            if (l == 0 || aic < best_aic) {
                best_aic = aic;
                best = l;
            }
        }
    }

    // Final regression with the chosen lag on rows j = best..n-2. The
    // coefficients come from the (well-conditioned) normal equations; the
    // residual sum of squares is summed explicitly to avoid cancellation.
    const AdfGram g = adf_gram(x, d, best, best);
    const Eigen::Index q = static_cast<Eigen::Index>(best) + 2;
    Eigen::LDLT<Eigen::MatrixXd> ldlt(g.G);
    if (ldlt.info() != Eigen::Success)
        fail(ErrorKind::numerical, "ADF regression matrix is singular");
    const Eigen::VectorXd beta = ldlt.solve(g.Xy);
    double rss = 0.0;
    for (std::size_t j = best; j < d.size(); ++j) {
        double fit = beta[0] + beta[1] * x[j];
        for (std::size_t i = 1; i <= best; ++i)
            fit += beta[static_cast<Eigen::Index>(i) + 1] * d[j - i];
        const double r = d[j] - fit;
        rss += r * r;
    }
    const double dof = static_cast<double>(g.m) - static_cast<double>(q);
    if (!(dof > 0.0))
        fail(ErrorKind::not_enough_data, "ADF test: no degrees of freedom left");
    const Eigen::MatrixXd Ginv = ldlt.solve(Eigen::MatrixXd::Identity(q, q));
    const double se = std::sqrt(rss / dof * Ginv(1, 1));
    AdfResult r;
    r.stat = beta[1] / se;
    r.p = mackinnon_p_constant(r.stat);
    r.lags = best;
    r.nobs = g.m;
    return r;
}

} // namespace gyrf::core
