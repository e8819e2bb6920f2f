#include "ar/diagnostics.hpp"

#include "filter/kalman_ar.hpp"
#include "util/distributions.hpp"
#include "util/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gyrf::core {

LjungBox ljung_box(const double *e, std::size_t m, std::size_t lags, std::size_t model_df)
{
    LjungBox lb;
    lb.lags = lags;
    if (lags == 0 || lags >= m) {
        lb.q = lb.p = std::numeric_limits<double>::quiet_NaN();
        return lb;
    }
    double mean = 0.0;
    for (std::size_t t = 0; t < m; ++t)
        mean += e[t];
    mean /= static_cast<double>(m);
    double c0 = 0.0;
    for (std::size_t t = 0; t < m; ++t)
        c0 += (e[t] - mean) * (e[t] - mean);
    const double dm = static_cast<double>(m);
    double q = 0.0;
    for (std::size_t k = 1; k <= lags; ++k) {
        double ck = 0.0;
        for (std::size_t t = k; t < m; ++t)
            ck += (e[t] - mean) * (e[t - k] - mean);
        const double rho = ck / c0;
        q += rho * rho / (dm - static_cast<double>(k));
    }
    lb.q = dm * (dm + 2.0) * q;
    lb.p = lags > model_df ? chi2_survival(lb.q, static_cast<double>(lags - model_df))
                           : std::numeric_limits<double>::quiet_NaN();
    return lb;
}

std::vector<std::complex<double>> characteristic_roots(const Eigen::VectorXd &a)
{
    const Eigen::Index p = a.size();
    Eigen::EigenSolver<Eigen::MatrixXd> es(companion_matrix(a), false);
    if (es.info() != Eigen::Success)
        fail(ErrorKind::numerical, "eigenvalues of the companion matrix did not converge");
    std::vector<std::complex<double>> roots(es.eigenvalues().data(), es.eigenvalues().data() + p);
    std::stable_sort(roots.begin(), roots.end(), [](const auto &l, const auto &r) {
        if (std::abs(l) != std::abs(r))
            return std::abs(l) > std::abs(r);
        return l.imag() > r.imag();
    });
    return roots;
}

} // namespace gyrf::core
