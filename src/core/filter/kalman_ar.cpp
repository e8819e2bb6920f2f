#include "filter/kalman_ar.hpp"

#include "util/error.hpp"

#include <cmath>

namespace gyrf::core {

Eigen::VectorXd ar_autocovariance(const Eigen::VectorXd &a, double var_w, std::size_t lags)
{
    const Eigen::Index p = a.size();
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(p + 1, p + 1);
    for (Eigen::Index k = 0; k <= p; ++k)
        for (Eigen::Index i = 1; i <= p; ++i)
            M(k, std::abs(k - i)) -= a[i - 1];
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p + 1);
    rhs[0] = var_w;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
    if (!lu.isInvertible())
        fail(ErrorKind::numerical, "autocovariance system of the AR model is singular");
    Eigen::VectorXd g = lu.solve(rhs);
    Eigen::VectorXd out(lags);
    for (std::size_t k = 0; k < lags; ++k) {
        if (k <= static_cast<std::size_t>(p)) {
            out[k] = g[k];
        } else { // extend by the AR recursion
            double s = 0.0;
            for (Eigen::Index i = 1; i <= p; ++i)
                s += a[i - 1] * out[k - i];
            out[k] = s;
        }
    }
    return out;
}

Eigen::MatrixXd companion_matrix(const Eigen::VectorXd &a)
{
    const Eigen::Index p = a.size();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(p, p);
    A.row(0) = a.transpose();
    for (Eigen::Index i = 1; i < p; ++i)
        A(i, i - 1) = 1.0;
    return A;
}

bool ar_is_stationary(const Eigen::VectorXd &a)
{
    Eigen::EigenSolver<Eigen::MatrixXd> es(companion_matrix(a), false);
    if (es.info() != Eigen::Success)
        return false;
    return es.eigenvalues().cwiseAbs().maxCoeff() < 1.0;
}

bool ar_has_stationary_variance(const Eigen::VectorXd &a)
{
    if (!ar_is_stationary(a))
        return false;
    try {
        const Eigen::VectorXd g = ar_autocovariance(a, 1.0, 1);
        return std::isfinite(g[0]) && g[0] > 0.0;
    } catch (const Error &) {
        return false;
    }
}

Eigen::MatrixXd stationary_covariance(const Eigen::VectorXd &a, double var_w)
{
    const Eigen::Index p = a.size();
    const Eigen::VectorXd gamma = ar_autocovariance(a, var_w, static_cast<std::size_t>(p));
    Eigen::MatrixXd P(p, p);
    for (Eigen::Index i = 0; i < p; ++i)
        for (Eigen::Index j = 0; j < p; ++j)
            P(i, j) = gamma[std::abs(i - j)];
    return P;
}

void predict_state(const Eigen::VectorXd &a, Eigen::VectorXd &x)
{
    const double z = a.dot(x);
    for (Eigen::Index i = a.size() - 1; i >= 1; --i)
        x[i] = x[i - 1];
    x[0] = z;
}

void predict_covariance(const Eigen::VectorXd &a, double var_w, const Eigen::MatrixXd &P, Eigen::MatrixXd &Pp,
                        Eigen::VectorXd &aP)
{
    const Eigen::Index p = a.size();
    aP.noalias() = P * a; // P symmetric: (a^T P)^T
    Pp(0, 0) = a.dot(aP) + var_w;
    for (Eigen::Index j = 1; j < p; ++j)
        Pp(0, j) = Pp(j, 0) = aP[j - 1];
    if (p > 1)
        Pp.bottomRightCorner(p - 1, p - 1) = P.topLeftCorner(p - 1, p - 1);
}

KalmanSums kalman_ar(const Eigen::VectorXd &a, double var_w, double var_v, const double *y,
                     std::size_t n, double *z, double *z_sd, double *std_innovation)
{
    const Eigen::Index p = a.size();
    static const double kLog2Pi = std::log(2.0 * M_PI);
    Eigen::MatrixXd P = stationary_covariance(a, var_w);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
    Eigen::VectorXd aP(p), K(p);
    Eigen::MatrixXd Pp(p, p), Pold(p, p);
    KalmanSums sums;
    bool steady = false;
    double f = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        predict_state(a, x);
        if (!steady) {
            predict_covariance(a, var_w, P, Pp, aP);
            f = Pp(0, 0) + var_v;
            K = Pp.col(0) / f;
        }
        const double e = y[k] - x[0];
        x += K * e;
        if (!steady) {
            Pold = P;
            P.noalias() = Pp - K * Pp.row(0);
            // Once converged, P (and so K, f) no longer change.
            const double scale = P.cwiseAbs().maxCoeff();
            if (k > static_cast<std::size_t>(p) &&
                (P - Pold).cwiseAbs().maxCoeff() <= 1e-15 * scale)
                steady = true;
        }
        sums.sum_e2_over_f += e * e / f;
        sums.sum_log_f += std::log(f);
        if (z)
            z[k] = x[0];
        if (z_sd)
            z_sd[k] = std::sqrt(std::max(P(0, 0), 0.0));
        if (std_innovation)
            std_innovation[k] = e / std::sqrt(f);
    }
    sums.loglik = -0.5 * (static_cast<double>(n) * kLog2Pi + sums.sum_log_f + sums.sum_e2_over_f);
    return sums;
}

} // namespace gyrf::core
