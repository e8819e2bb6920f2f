#include "allan/noise_terms.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace gyrf::core {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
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
} // namespace

NoiseTerms fit_noise_terms(const std::vector<double> &tau, const std::vector<double> &dev,
                           const std::vector<double> &edf)
{
    NoiseTerms out;
    out.sigma.fill(kNaN);
    const std::size_t n = tau.size();
    // Rows scaled by sqrt(weight): A_ik sqrt(w_i), b_i sqrt(w_i).
    Eigen::MatrixXd A(static_cast<Eigen::Index>(n), 5);
    Eigen::VectorXd b(static_cast<Eigen::Index>(n));
    Eigen::Index rows = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double v = dev[i] * dev[i];
        const double e = std::isfinite(edf[i]) && edf[i] > 0 ? edf[i] : 1.0;
        if (!(v > 0.0))
            continue;
        const double sw = std::sqrt(e / 2.0) / v;
        for (int k = 0; k < 5; ++k)
            A(rows, k) = basis(k, tau[i]) * sw;
        b[rows] = v * sw;
        ++rows;
    }
    A.conservativeResize(rows, 5);
    b.conservativeResize(rows);
    if (rows == 0)
        return out;
    double best_rss = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_c;
    int best_set = 0;
    for (int set = 1; set < 32; ++set) {
        std::vector<int> cols;
        for (int k = 0; k < 5; ++k)
            if (set & (1 << k))
                cols.push_back(k);
        if (static_cast<Eigen::Index>(cols.size()) > rows)
            continue;
        Eigen::MatrixXd As(rows, static_cast<Eigen::Index>(cols.size()));
        for (std::size_t j = 0; j < cols.size(); ++j)
            As.col(static_cast<Eigen::Index>(j)) = A.col(cols[j]);
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
        if (qr.rank() < static_cast<Eigen::Index>(cols.size()))
            continue;
        const Eigen::VectorXd c = qr.solve(b);
        if ((c.array() < 0.0).any())
            continue;
        const double rss = (As * c - b).squaredNorm();
        if (rss < best_rss) {
            best_rss = rss;
            best_c = c;
            best_set = set;
        }
    }
    if (best_set == 0)
        return out;
    std::vector<int> cols;
    for (int k = 0; k < 5; ++k)
        if (best_set & (1 << k))
            cols.push_back(k);
    Eigen::MatrixXd As(rows, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t j = 0; j < cols.size(); ++j)
        As.col(static_cast<Eigen::Index>(j)) = A.col(cols[j]);
    // Covariance of the squared coefficients: (A^T W A)^{-1}, scaled by the
    // reduced chi-square when the model does not fit within the error bars.
    const Eigen::MatrixXd cov0 = (As.transpose() * As).inverse();
    const double dof = static_cast<double>(rows) - static_cast<double>(cols.size());
    double scale = dof > 0 ? std::max(1.0, best_rss / dof) : 1.0;
    // The points are not independent: estimates at taus closer than an octave
    // share most of their data. Counting one independent point per octave
    // spanned (measured: octave sets give z-scores within +-2.5 on synthetic
    // series, 10 points per decade without this correction up to 10) inflates
    // the covariance by the density of points per octave.
    double tmin = tau[0], tmax = tau[0];
    for (double t : tau) {
        tmin = std::min(tmin, t);
        tmax = std::max(tmax, t);
    }
    const double octaves = std::log2(tmax / tmin) + 1.0;
    scale *= std::max(1.0, static_cast<double>(rows) / octaves);
    for (std::size_t j = 0; j < cols.size(); ++j) {
        const int k = cols[j];
        const double c2 = best_c[static_cast<Eigen::Index>(j)];
        const double s2 = std::sqrt(cov0(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)) * scale);
        out.value[k] = std::sqrt(c2);
        // Delta method, sd(sqrt(c)) = sd(c) / (2 sqrt(c)); at c = 0 use sqrt(sd(c)).
        out.sigma[k] = c2 > 0 ? s2 / (2.0 * std::sqrt(c2)) : std::sqrt(s2);
        out.found[k] = true;
    }
    for (int k = 0; k < 5; ++k)
        if (!out.found[k]) {
            out.value[k] = 0.0;
            out.found[k] = true; // fitted as exactly zero (active constraint)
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
