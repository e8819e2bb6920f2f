#include "allan/noise_terms.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gyrf::core {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTerms = 5;
const double kBiasFactor = 2.0 * std::log(2.0) / M_PI; // (0.664)^2, IEEE 952 eq. C.20

double basis(int k, double tau)
{
    switch (k) {
    case 0: return 3.0 / (tau * tau);
    case 1: return 1.0 / tau;
    case 2: return kBiasFactor;
    case 3: return tau / 3.0;
    default: return tau * tau / 2.0;
    }
}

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
// of some active set, so solve all 31 and keep the best feasible one.
SubsetFit nnls_by_subsets(const Eigen::MatrixXd &A, const Eigen::VectorXd &b)
{
    SubsetFit best;
    for (int set = 1; set < (1 << kTerms); ++set) {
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

// Correlation of overlapping Allan-variance estimates one octave apart, by
// dominant power-law noise alpha (PSD of the rate ~ f^alpha): measured here on
// 400 realisations of 2^14 samples per type (Kasdin-Walter generated; octave
// m = 1..4096): white PM 0.42, flicker PM 0.42, white FM 0.55, flicker FM 0.67,
// random-walk FM 0.88. Estimates share data, so they are far from independent;
// the long-tau points of a random walk most of all.
double octave_correlation(double alpha)
{
    if (!std::isfinite(alpha))
        return 0.55;
    const double table[5] = {0.88, 0.67, 0.55, 0.42, 0.42}; // alpha -2 .. 2
    const double a = std::min(2.0, std::max(-2.0, alpha)) + 2.0;
    const int i = std::min(3, static_cast<int>(a));
    return table[i] + (a - i) * (table[i + 1] - table[i]);
}

// Correlation matrix of the estimates: exp(-|u_i - u_j|) on a warped axis u
// whose step between neighbouring taus is -ln(rho) per octave spanned (rho of
// the two points averaged). An exponential kernel on any monotone axis is
// positive definite, so the matrix always factors; with constant rho it gives
// rho^(octaves apart), which matches the measured lag-2 correlations to ~0.1.
Eigen::MatrixXd estimate_correlation(const std::vector<double> &log2_tau, const std::vector<double> &rate)
{
    const auto n = static_cast<Eigen::Index>(log2_tau.size());
    std::vector<double> u(log2_tau.size(), 0.0);
    for (std::size_t i = 1; i < u.size(); ++i)
        u[i] = u[i - 1] + 0.5 * (rate[i] + rate[i - 1]) * std::abs(log2_tau[i] - log2_tau[i - 1]);
    Eigen::MatrixXd C(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j)
            C(i, j) = std::exp(-std::abs(u[static_cast<std::size_t>(i)] - u[static_cast<std::size_t>(j)]));
    return C;
}
} // namespace

NoiseTerms fit_noise_terms(const std::vector<double> &tau, const std::vector<double> &dev,
                           const std::vector<double> &edf, const std::vector<double> &alpha,
                           double record_s)
{
    NoiseTerms out;
    out.sigma.fill(kNaN);
    // Usable points: positive variance, in increasing tau.
    std::vector<std::size_t> use;
    for (std::size_t i = 0; i < tau.size(); ++i)
        if (dev[i] * dev[i] > 0.0 && tau[i] > 0.0)
            use.push_back(i);
    std::sort(use.begin(), use.end(), [&](std::size_t i, std::size_t j) { return tau[i] < tau[j]; });
    const auto rows = static_cast<Eigen::Index>(use.size());
    if (rows == 0)
        return out;
    Eigen::MatrixXd X(rows, kTerms);
    Eigen::VectorXd v(rows), e(rows);
    std::vector<double> log2_tau, decorrelation;
    for (Eigen::Index r = 0; r < rows; ++r) {
        const std::size_t i = use[static_cast<std::size_t>(r)];
        for (int k = 0; k < kTerms; ++k)
            X(r, k) = basis(k, tau[i]);
        v[r] = dev[i] * dev[i];
        e[r] = std::isfinite(edf[i]) && edf[i] > 0 ? edf[i] : 1.0;
        log2_tau.push_back(std::log2(tau[i]));
        decorrelation.push_back(-std::log(octave_correlation(i < alpha.size() ? alpha[i] : kNaN)));
    }
    // Generalised least squares: Var(v_i) = 2 m_i^2 / edf_i around the model
    // m_i, correlations from estimate_correlation. Whitening by the Cholesky
    // factor L of the correlation turns it into ordinary LS on L^-1 D^-1 X.
    const Eigen::LLT<Eigen::MatrixXd> chol(estimate_correlation(log2_tau, decorrelation));
    if (chol.info() != Eigen::Success)
        return out;
    // The scale D is first formed from the observed variances, then from the
    // fitted model until the active set and coefficients settle (iteratively
    // reweighted): observed-variance weights favour points that came out low
    // and bias every term down (measured: K 10-20 % low on rate random walk).
    Eigen::VectorXd model = v;
    SubsetFit fit;
    Eigen::MatrixXd A;
    for (int pass = 0; pass < 20; ++pass) {
        Eigen::VectorXd inv_sd(rows);
        for (Eigen::Index r = 0; r < rows; ++r)
            inv_sd[r] = std::sqrt(e[r] / 2.0) / std::max(model[r], 1e-300);
        A = chol.matrixL().solve(inv_sd.asDiagonal() * X);
        const Eigen::VectorXd b = chol.matrixL().solve(inv_sd.cwiseProduct(v));
        const SubsetFit next = nnls_by_subsets(A, b);
        if (next.set == 0)
            break;
        Eigen::VectorXd full = Eigen::VectorXd::Zero(kTerms);
        const std::vector<int> cols = columns_of(next.set);
        for (std::size_t j = 0; j < cols.size(); ++j)
            full[cols[j]] = next.c[static_cast<Eigen::Index>(j)];
        const Eigen::VectorXd next_model = X * full;
        const bool settled = pass > 0 && next.set == fit.set &&
                             ((next_model - model).cwiseAbs().array() <= 1e-9 * model.array()).all();
        fit = next;
        model = next_model;
        if (settled)
            break;
    }
    if (fit.set == 0)
        return out;
    // Covariance of the squared coefficients: (A^T A)^{-1} of the whitened
    // system, scaled by the reduced chi-square when the model does not fit
    // within the error bars.
    const double dof = static_cast<double>(rows) - static_cast<double>(columns_of(fit.set).size());
    const double scale = dof > 0 ? std::max(1.0, fit.rss / dof) : 1.0;
    // sd of each squared coefficient, from the normal matrix of the chosen set;
    // a term held at zero gets the sd it would have if freed alongside the
    // others (NaN when that set is rank-deficient).
    auto sd_of_squared = [&](int set, int k) {
        const std::vector<int> cols = columns_of(set);
        const Eigen::MatrixXd As = select_columns(A, cols);
        if (static_cast<Eigen::Index>(cols.size()) > rows)
            return kNaN;
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
        if (qr.rank() < static_cast<Eigen::Index>(cols.size()))
            return kNaN;
        const Eigen::MatrixXd cov = (As.transpose() * As).inverse();
        for (std::size_t j = 0; j < cols.size(); ++j)
            if (cols[j] == k)
                return std::sqrt(cov(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)) * scale);
        return kNaN;
    };
    const std::vector<int> cols = columns_of(fit.set);
    for (int k = 0; k < kTerms; ++k) {
        out.found[k] = true; // a term outside the set is fitted as exactly zero
        if (fit.set & (1 << k)) {
            std::size_t j = 0;
            while (cols[j] != k)
                ++j;
            const double c2 = fit.c[static_cast<Eigen::Index>(j)];
            const double s2 = sd_of_squared(fit.set, k);
            out.value[k] = std::sqrt(c2);
            // Delta method, sd(sqrt(c)) = sd(c) / (2 sqrt(c)); at c = 0 sqrt(sd(c)).
            out.sigma[k] = c2 > 0 ? s2 / (2.0 * std::sqrt(c2)) : std::sqrt(s2);
        } else {
            // Zero, with a one-sided 1-sigma bound: the square root of the sd the
            // squared term would have if it were freed.
            out.value[k] = 0.0;
            out.sigma[k] = std::sqrt(sd_of_squared(fit.set | (1 << k), k));
        }
    }
    // One record cannot tell a rate ramp from the trend its own rate random
    // walk happens to take: the least-squares slope of a Wiener process of
    // intensity K^2 over a record of T s has variance 6 K^2 / (5 T) (from
    // Var = (12/T^3)^2 int int (s-T/2)(t-T/2) K^2 min(s,t) ds dt; checked by
    // simulation to 0.3 %). That much is added to R's variance.
    if (record_s > 0 && std::isfinite(out.sigma[3]) && std::isfinite(out.sigma[4])) {
        const double k_upper = out.value[3] + out.sigma[3];
        out.sigma[4] = std::sqrt(out.sigma[4] * out.sigma[4] + 1.2 * k_upper * k_upper / record_s);
    }
    return out;
}

NoiseTerms slope_noise_terms(const std::vector<double> &tau, const std::vector<double> &dev,
                             const std::vector<double> &ci_low, const std::vector<double> &ci_high)
{
    NoiseTerms out;
    out.sigma.fill(kNaN);
    const std::size_t n = tau.size();
    if (n < 2)
        return out;
    // Local slope at point i: centred where possible.
    std::vector<double> slope(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t a = i == 0 ? 0 : i - 1, c = i + 1 < n ? i + 1 : i;
        slope[i] = (std::log(dev[c]) - std::log(dev[a])) / (std::log(tau[c]) - std::log(tau[a]));
    }
    const double target[5] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    // sigma on the asymptote at tau_ref: Q: sqrt(3) Q / tau, N: N / sqrt(tau),
    // B: 0.664 B, K: K sqrt(tau / 3), R: R tau / sqrt(2) (IEEE 952 Annex C).
    for (int k = 0; k < 5; ++k) {
        std::size_t best = n;
        double best_gap = 0.25;
        for (std::size_t i = 0; i < n; ++i) {
            const double gap = std::abs(slope[i] - target[k]);
            if (gap <= best_gap) {
                best_gap = gap;
                best = i;
            }
        }
        if (k == 2) { // bias instability: the minimum of the curve, where the slope is 0
            std::size_t imin = 0;
            for (std::size_t i = 1; i < n; ++i)
                if (dev[i] < dev[imin])
                    imin = i;
            best = (imin > 0 && imin + 1 < n) ? imin : n; // a minimum at an end is not a flat floor
        }
        if (best == n)
            continue;
        const double t = tau[best], s = dev[best];
        double v = 0.0;
        switch (k) {
        case 0: v = s * t / std::sqrt(3.0); break;
        case 1: v = s * std::sqrt(t); break;
        case 2: v = s / std::sqrt(kBiasFactor); break;
        case 3: v = s * std::sqrt(3.0 / t); break;
        default: v = s * std::sqrt(2.0) / t; break;
        }
        out.value[k] = v;
        const double rel = (ci_high[best] - ci_low[best]) / (2.0 * s);
        out.sigma[k] = std::isfinite(rel) ? v * rel : kNaN;
        out.found[k] = true;
    }
    return out;
}

} // namespace gyrf::core
