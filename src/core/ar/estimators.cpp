#include "ar/estimators.hpp"

// GCC 12 reports a false -Wuse-after-free inside Eigen's aligned_free for the
// Eigen temporaries of this file (GCC bug 104475 family); Eigen is not at fault.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#pragma GCC diagnostic ignored "-Wuse-after-free"
#endif

#include "filter/kalman_ar.hpp"
#include "util/error.hpp"
#include "util/minimize.hpp"

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <limits>
#include <string>

namespace gyrf::core {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::MatrixXd toeplitz(const Eigen::VectorXd &r, Eigen::Index p)
{
    Eigen::MatrixXd T(p, p);
    for (Eigen::Index i = 0; i < p; ++i)
        for (Eigen::Index j = 0; j < p; ++j)
            T(i, j) = r[std::abs(i - j)];
    return T;
}

// Asymptotic standard errors of Yule-Walker/Burg estimates: Cov(a) = var_w
// Gamma_p^{-1} / n and sd(var_w) = var_w sqrt(2/n) (Brockwell & Davis 2016,
// section 5.1.1, Gaussian case).
void asymptotic_se(ArFit &fit, const Eigen::VectorXd &r, std::size_t n)
{
    const Eigen::Index p = fit.a.size();
    const Eigen::MatrixXd inv = toeplitz(r, p).ldlt().solve(Eigen::MatrixXd::Identity(p, p));
    fit.a_se = (fit.var_w * inv.diagonal() / static_cast<double>(n)).cwiseSqrt();
    fit.var_w_se = fit.var_w * std::sqrt(2.0 / static_cast<double>(n));
}

void require_length(std::size_t n, std::size_t p)
{
    if (n < 3 * (p + 1) || n < 10)
        fail(ErrorKind::not_enough_data, "AR(" + std::to_string(p) + ") needs at least " +
                                             std::to_string(std::max<std::size_t>(10, 3 * (p + 1))) +
                                             " samples, got " + std::to_string(n));
}
} // namespace

double gaussian_loglik(double m, double var)
{
    return -0.5 * m * (std::log(2.0 * M_PI * var) + 1.0);
}

Eigen::VectorXd autocovariance_biased(const double *x, std::size_t n, std::size_t maxlag)
{
    Eigen::VectorXd r(static_cast<Eigen::Index>(maxlag) + 1);
    for (std::size_t k = 0; k <= maxlag; ++k) {
        double s = 0.0;
        for (std::size_t t = k; t < n; ++t)
            s += x[t] * x[t - k];
        r[static_cast<Eigen::Index>(k)] = s / static_cast<double>(n);
    }
    return r;
}

Eigen::VectorXd reflection_to_ar(const Eigen::VectorXd &r)
{
    const Eigen::Index p = r.size();
    Eigen::VectorXd a = Eigen::VectorXd::Zero(p), prev(p);
    for (Eigen::Index m = 0; m < p; ++m) {
        prev = a;
        a[m] = r[m];
        for (Eigen::Index j = 0; j < m; ++j)
            a[j] = prev[j] - r[m] * prev[m - 1 - j];
    }
    return a;
}

bool ar_to_reflection(const Eigen::VectorXd &a_in, Eigen::VectorXd &r)
{
    const Eigen::Index p = a_in.size();
    r.resize(p);
    Eigen::VectorXd a = a_in, prev(p);
    for (Eigen::Index m = p - 1; m >= 0; --m) {
        const double k = a[m];
        r[m] = k;
        if (!(std::abs(k) < 1.0))
            return false;
        prev = a;
        for (Eigen::Index j = 0; j < m; ++j)
            a[j] = (prev[j] + k * prev[m - 1 - j]) / (1.0 - k * k);
    }
    return true;
}

// ---- Yule-Walker: Levinson-Durbin on the biased autocovariance ----

namespace {
struct Levinson {
    Eigen::VectorXd reflection; // r_1..r_pmax
    std::vector<double> var;    // innovation variance of orders 1..pmax
};

Levinson levinson_durbin(const Eigen::VectorXd &r, std::size_t pmax)
{
    Levinson out;
    out.reflection.resize(static_cast<Eigen::Index>(pmax));
    Eigen::VectorXd a = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(pmax)), prev = a;
    double v = r[0];
    for (std::size_t m = 0; m < pmax; ++m) {
        double acc = r[static_cast<Eigen::Index>(m) + 1];
        for (std::size_t j = 0; j < m; ++j)
            acc -= a[static_cast<Eigen::Index>(j)] * r[static_cast<Eigen::Index>(m - j)];
        const double k = acc / v;
        prev = a;
        a[static_cast<Eigen::Index>(m)] = k;
        for (std::size_t j = 0; j < m; ++j)
            a[static_cast<Eigen::Index>(j)] = prev[static_cast<Eigen::Index>(j)] -
                                              k * prev[static_cast<Eigen::Index>(m - 1 - j)];
        v *= (1.0 - k * k);
        out.reflection[static_cast<Eigen::Index>(m)] = k;
        out.var.push_back(v);
    }
    return out;
}
} // namespace

std::vector<double> yule_walker_variances(const double *x, std::size_t n, std::size_t pmax)
{
    require_length(n, pmax);
    return levinson_durbin(autocovariance_biased(x, n, pmax), pmax).var;
}

ArFit yule_walker(const double *x, std::size_t n, std::size_t p)
{
    require_length(n, p);
    const Eigen::VectorXd r = autocovariance_biased(x, n, p);
    if (!(r[0] > 0.0))
        fail(ErrorKind::bad_data, "series has zero variance");
    const Levinson lev = levinson_durbin(r, p);
    ArFit fit;
    fit.a = reflection_to_ar(lev.reflection);
    fit.var_w = lev.var.back();
    fit.nobs = static_cast<double>(n);
    fit.free_parameters = static_cast<double>(p) + 1.0;
    fit.loglik = gaussian_loglik(fit.nobs, fit.var_w);
    asymptotic_se(fit, r, n);
    fit.residuals = ar_residuals(x, n, fit.a);
    return fit;
}

// ---- Burg: lattice of forward/backward prediction errors ----

namespace {
struct BurgLattice {
    Eigen::VectorXd reflection;
    std::vector<double> var; // orders 1..pmax
};

// Stage m: k_m = 2 sum f_{m-1}(t) b_{m-1}(t-1) / sum (f_{m-1}(t)^2 + b_{m-1}(t-1)^2),
// t = m..n-1; f_m(t) = f_{m-1}(t) - k_m b_{m-1}(t-1), b_m(t) = b_{m-1}(t-1) - k_m f_{m-1}(t).
// var_m = sum_{t=m}^{n-1} (f_m(t)^2 + b_m(t)^2) / (2 (n - m)): the same quantity as
// statsmodels' pacf_burg, (1 - k_m^2) d_m / (2 (n - m)), summed directly here.
BurgLattice burg_lattice(const double *x, std::size_t n, std::size_t pmax)
{
    BurgLattice out;
    out.reflection.resize(static_cast<Eigen::Index>(pmax));
    std::vector<double> f(x, x + n), b(x, x + n);
    for (std::size_t m = 1; m <= pmax; ++m) {
        double num = 0.0, den = 0.0;
        for (std::size_t t = m; t < n; ++t) {
            num += f[t] * b[t - 1];
            den += f[t] * f[t] + b[t - 1] * b[t - 1];
        }
        if (!(den > 0.0))
            fail(ErrorKind::bad_data, "series has zero variance");
        const double k = 2.0 * num / den;
        // Update from the top so b[t-1] still holds stage m-1 when read.
        double ss = 0.0;
        for (std::size_t t = n - 1; t >= m; --t) {
            const double ft = f[t], bt1 = b[t - 1];
            f[t] = ft - k * bt1;
            b[t] = bt1 - k * ft;
            ss += f[t] * f[t] + b[t] * b[t];
        }
        out.reflection[static_cast<Eigen::Index>(m - 1)] = k;
        out.var.push_back(ss / (2.0 * static_cast<double>(n - m)));
    }
    return out;
}
} // namespace

std::vector<double> burg_variances(const double *x, std::size_t n, std::size_t pmax)
{
    require_length(n, pmax);
    return burg_lattice(x, n, pmax).var;
}

ArFit burg(const double *x, std::size_t n, std::size_t p)
{
    require_length(n, p);
    const BurgLattice lat = burg_lattice(x, n, p);
    ArFit fit;
    fit.a = reflection_to_ar(lat.reflection);
    fit.var_w = lat.var.back();
    fit.nobs = static_cast<double>(n);
    fit.free_parameters = static_cast<double>(p) + 1.0;
    fit.loglik = gaussian_loglik(fit.nobs, fit.var_w);
    asymptotic_se(fit, autocovariance_biased(x, n, p), n);
    fit.residuals = ar_residuals(x, n, fit.a);
    return fit;
}

// ---- Conditional least squares ----

std::vector<double> least_squares_rss_common(const double *x, std::size_t n, std::size_t pmax)
{
    require_length(n, pmax);
    // QR of the augmented matrix [X y] on the common rows: for nested models of
    // the first p columns, RSS_p = sum_{j=p}^{pmax} R(j, pmax)^2 (Golub & Van Loan,
    // section 5.3), one factorisation for every order.
    const Eigen::Index m = static_cast<Eigen::Index>(n - pmax);
    const Eigen::Index q = static_cast<Eigen::Index>(pmax);
    Eigen::MatrixXd M(m, q + 1);
    for (Eigen::Index row = 0; row < m; ++row) {
        const std::size_t t = pmax + static_cast<std::size_t>(row);
        for (Eigen::Index j = 0; j < q; ++j)
            M(row, j) = x[t - 1 - static_cast<std::size_t>(j)];
        M(row, q) = x[t];
    }
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    const Eigen::MatrixXd &R = qr.matrixQR();
    std::vector<double> rss(pmax);
    for (std::size_t p = 1; p <= pmax; ++p) {
        double s = 0.0;
        for (Eigen::Index j = static_cast<Eigen::Index>(p); j <= q; ++j)
            s += R(j, q) * R(j, q);
        rss[p - 1] = s;
    }
    return rss;
}

ArFit least_squares(const double *x, std::size_t n, std::size_t p)
{
    require_length(n, p);
    const Eigen::Index m = static_cast<Eigen::Index>(n - p);
    const Eigen::Index q = static_cast<Eigen::Index>(p);
    Eigen::MatrixXd X(m, q);
    Eigen::VectorXd y(m);
    for (Eigen::Index row = 0; row < m; ++row) {
        const std::size_t t = p + static_cast<std::size_t>(row);
        for (Eigen::Index j = 0; j < q; ++j)
            X(row, j) = x[t - 1 - static_cast<std::size_t>(j)];
        y[row] = x[t];
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
    if (qr.rank() < q)
        fail(ErrorKind::numerical, "least squares: lagged regressors are collinear");
    ArFit fit;
    fit.a = qr.solve(y);
    fit.residuals = ar_residuals(x, n, fit.a);
    double rss = 0.0;
    for (double e : fit.residuals)
        rss += e * e;
    const double dm = static_cast<double>(m);
    fit.var_w = rss / dm;
    fit.nobs = dm;
    fit.free_parameters = static_cast<double>(p) + 1.0;
    fit.loglik = gaussian_loglik(dm, fit.var_w);
    // OLS covariance var_w (X^T X)^{-1}, from the normal matrix (p is small).
    const Eigen::MatrixXd inv = (X.transpose() * X).ldlt().solve(Eigen::MatrixXd::Identity(q, q));
    fit.a_se = (fit.var_w * inv.diagonal()).cwiseSqrt();
    fit.var_w_se = fit.var_w * std::sqrt(2.0 / dm);
    return fit;
}

std::vector<double> ar_residuals(const double *x, std::size_t n, const Eigen::VectorXd &a)
{
    const std::size_t p = static_cast<std::size_t>(a.size());
    std::vector<double> e;
    e.reserve(n > p ? n - p : 0);
    for (std::size_t t = p; t < n; ++t) {
        double fit = 0.0;
        for (std::size_t i = 0; i < p; ++i)
            fit += a[static_cast<Eigen::Index>(i)] * x[t - 1 - i];
        e.push_back(x[t] - fit);
    }
    return e;
}

// ---- Exact maximum likelihood of AR(p) + white measurement noise ----

namespace {

// Unconstrained parameters theta = (atanh r_1..r_p, ln lambda), lambda = var_v/var_w.
// The tanh map keeps every reflection coefficient in (-1, 1), i.e. the AR part
// stationary (Jones 1980; Monahan 1984); var_w is concentrated out of the
// likelihood: for fixed a and lambda its ML value is sum(e^2/f)/n with the
// filter run at var_w = 1 (Harvey 1989, section 3.4).
constexpr double kMaxAbsAtanh = 12.0;  // |r| < 1 - 7.6e-11
constexpr double kMaxAbsLogRatio = 40.0;

bool theta_to_model(const Eigen::VectorXd &theta, Eigen::Index p, Eigen::VectorXd &a, double &lambda)
{
    for (Eigen::Index i = 0; i < p; ++i)
        if (!(std::abs(theta[i]) <= kMaxAbsAtanh))
            return false;
    if (!(std::abs(theta[p]) <= kMaxAbsLogRatio))
        return false;
    a = reflection_to_ar(theta.head(p).array().tanh().matrix());
    lambda = std::exp(theta[p]);
    return true;
}

// -lnL / n with var_w concentrated out (its ML value sum(e^2/f) / n), from the
// filter's sums at var_w = 1; +inf where that is not finite.
double negloglik_per_sample_of(const KalmanSums &s, std::size_t n)
{
    const double dn = static_cast<double>(n);
    const double var_w = s.sum_e2_over_f / dn;
    if (!(var_w > 0.0) || !std::isfinite(s.sum_log_f))
        return std::numeric_limits<double>::infinity();
    const double loglik = -0.5 * dn * (std::log(2.0 * M_PI) + 1.0 + std::log(var_w)) - 0.5 * s.sum_log_f;
    return -loglik / dn;
}

double concentrated_negloglik_per_sample(const double *x, std::size_t n, const Eigen::VectorXd &theta,
                                         Eigen::Index p, double *var_w_out = nullptr)
{
    Eigen::VectorXd a;
    double lambda = 0.0;
    if (!theta_to_model(theta, p, a, lambda))
        return std::numeric_limits<double>::infinity();
    const KalmanSums s = kalman_ar(a, 1.0, lambda, x, n, nullptr, nullptr, nullptr);
    if (var_w_out)
        *var_w_out = s.sum_e2_over_f / static_cast<double>(n);
    return negloglik_per_sample_of(s, n);
}

// d a / d r of reflection_to_ar (column i: the derivative by r_i), by
// forward-mode differentiation of the same step-up recursion.
Eigen::MatrixXd reflection_to_ar_jacobian(const Eigen::VectorXd &r)
{
    const Eigen::Index p = r.size();
    Eigen::VectorXd a = Eigen::VectorXd::Zero(p), prev(p);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(p, p), prevD(p, p);
    for (Eigen::Index m = 0; m < p; ++m) {
        prev = a;
        prevD = D;
        a[m] = r[m];
        D.row(m).setZero();
        D(m, m) = 1.0;
        for (Eigen::Index j = 0; j < m; ++j) {
            a[j] = prev[j] - r[m] * prev[m - 1 - j];
            D.row(j) = prevD.row(j) - r[m] * prevD.row(m - 1 - j);
            D(j, m) -= prev[m - 1 - j];
        }
    }
    return D;
}

// concentrated_negloglik_per_sample and its gradient in theta (into g), from
// one pass of the filter with derivatives: J = (ln 2 pi + 1 + ln(S/n) + L/n) / 2 with
// S = sum e^2/f, L = sum ln f, so dJ = dS / (2 S) + dL / (2 n), chained through
// a(r = tanh theta) and lambda = exp(theta_p). g is NaN where the objective is
// not finite (the value then +inf).
double concentrated_negloglik_and_gradient(const double *x, std::size_t n, const Eigen::VectorXd &theta,
                                           Eigen::Index p, Eigen::VectorXd &g)
{
    Eigen::VectorXd a;
    double lambda = 0.0;
    g = Eigen::VectorXd::Constant(p + 1, std::numeric_limits<double>::quiet_NaN());
    if (!theta_to_model(theta, p, a, lambda))
        return std::numeric_limits<double>::infinity();
    const KalmanSumsGradient kg = kalman_ar_gradient(a, lambda, x, n);
    const double value = negloglik_per_sample_of(kg.sums, n);
    if (!std::isfinite(value))
        return value;
    const double S = kg.sums.sum_e2_over_f, dn = static_cast<double>(n);
    const Eigen::VectorXd dpsi = kg.d_e2_over_f / (2.0 * S) + kg.d_log_f / (2.0 * dn);
    const Eigen::VectorXd r = theta.head(p).array().tanh().matrix();
    const Eigen::MatrixXd D = reflection_to_ar_jacobian(r);
    g.head(p) = (D.transpose() * dpsi.head(p)).cwiseProduct((1.0 - r.array().square()).matrix());
    g[p] = dpsi[p] * lambda;
    return value;
}

} // namespace

namespace {
// Records longer than this are searched in the frequency domain first: every
// start runs to the optimum of the Whittle likelihood of a Welch spectrum
// (cheap: a few thousand frequencies), the exact likelihood of the whole
// record picks the best of those optima, and the exact likelihood is then
// maximised from it, starting from the inverse of the Whittle objective's
// Hessian there (both objectives are per sample and asymptotically
// equivalent, so their curvature agrees). The starts exist to find the right basin (the AR + noise
// likelihood can have a second optimum that puts the variance in v); the
// optimum returned is the exact likelihood's.
constexpr std::size_t kWhittleFrom = std::size_t{1} << 16;
constexpr std::size_t kWelchSegment = 8192;

// Welch estimate of the spectrum of x at the frequencies 2 pi j / L,
// j = 1..L/2 (Hann window, half-overlapping segments; any constant factor is
// irrelevant to the Whittle fit below, whose scale is concentrated out).
std::vector<double> welch_spectrum(const double *x, std::size_t n, std::size_t L)
{
    Eigen::FFT<double> fft;
    std::vector<double> window(L), segment(L), power(L / 2, 0.0);
    for (std::size_t t = 0; t < L; ++t)
        window[t] = 0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(t) / static_cast<double>(L));
    std::vector<std::complex<double>> spectrum;
    for (std::size_t start = 0; start + L <= n; start += L / 2) {
        for (std::size_t t = 0; t < L; ++t)
            segment[t] = window[t] * x[start + t];
        fft.fwd(spectrum, segment);
        for (std::size_t j = 1; j <= L / 2; ++j)
            power[j - 1] += std::norm(spectrum[j]);
    }
    return power;
}

// e^{-i w_j} at the Welch frequencies w_j = 2 pi j / L, j = 1..L/2.
std::vector<std::complex<double>> welch_phasors(std::size_t L)
{
    std::vector<std::complex<double>> out(L / 2);
    for (std::size_t j = 1; j <= L / 2; ++j)
        out[j - 1] = std::polar(1.0, -2.0 * M_PI * static_cast<double>(j) / static_cast<double>(L));
    return out;
}

// -ln L_Whittle per sample up to a constant: (ln mean(I/g) + mean(ln g)) / 2
// with g(w) = 1 / |1 - sum a_k e^{-ikw}|^2 + lambda, the spectrum of AR(p) +
// noise in units of var_w / (2 pi).

double whittle_objective(const std::vector<double> &power, const std::vector<std::complex<double>> &phasors,
                         const Eigen::VectorXd &theta, Eigen::Index p)
{
    Eigen::VectorXd a;
    double lambda = 0.0;
    if (!theta_to_model(theta, p, a, lambda))
        return std::numeric_limits<double>::infinity();
    double sum_ratio = 0.0, sum_log = 0.0;
    for (std::size_t j = 1; j <= power.size(); ++j) {
        const std::complex<double> step = phasors[j - 1];
        std::complex<double> zk = 1.0, A = 1.0;
        for (Eigen::Index k = 0; k < p; ++k) {
            zk *= step;
            A -= a[k] * zk;
        }
        const double g = 1.0 / std::norm(A) + lambda;
        sum_ratio += power[j - 1] / g;
        sum_log += std::log(g);
    }
    const double m = static_cast<double>(power.size());
    if (!(sum_ratio > 0.0))
        return std::numeric_limits<double>::infinity();
    return 0.5 * (std::log(sum_ratio / m) + sum_log / m);
}

// Stopping rules of the exact maximisation (on -lnL / n): full, and the
// looser one order selection compares orders at (a change below about
// 3e-11 per sample: at low orders the optimum's lnL is then within about
// 3e-5 units of the full tolerance's on 1e6 samples; on the flat surfaces of
// orders 8-9 it has been seen 0.1 units short, still far below the ln n,
// about 14 units, a BIC step costs per parameter).
struct MlTolerance {
    double ftol, gtol;
};
constexpr MlTolerance kFullTolerance{1e-14, 1e-9};
constexpr MlTolerance kSelectionTolerance{1e-11, 1e-7};

MinimizeResult minimize_ml(const double *x, std::size_t n, Eigen::Index p, const Eigen::VectorXd &theta0,
                           const Eigen::MatrixXd &inverse_hessian0 = Eigen::MatrixXd(),
                           MlTolerance tol = kFullTolerance)
{
    auto objective = [&](const Eigen::VectorXd &theta) { return concentrated_negloglik_per_sample(x, n, theta, p); };
    auto value_and_gradient = [&](const Eigen::VectorXd &theta, Eigen::VectorXd &g) {
        return concentrated_negloglik_and_gradient(x, n, theta, p, g);
    };
    return minimize_bfgs_with_value_gradient(objective, value_and_gradient, theta0, 400, tol.ftol, tol.gtol,
                                             inverse_hessian0);
}

MlOptimum optimum_of(const double *x, std::size_t n, Eigen::Index ip, const MinimizeResult &best)
{
    if (!best.converged || !std::isfinite(best.value))
        fail(ErrorKind::numerical, "ML: optimiser did not converge for AR(" + std::to_string(ip) + ")");
    MlOptimum opt;
    opt.theta = best.x;
    opt.inverse_hessian = best.inverse_hessian;
    double lambda = 0.0;
    theta_to_model(best.x, ip, opt.a, lambda);
    concentrated_negloglik_per_sample(x, n, best.x, ip, &opt.var_w);
    opt.var_v = lambda * opt.var_w;
    opt.loglik = -best.value * static_cast<double>(n);
    return opt;
}
} // namespace

MlOptimum max_likelihood_optimum(const double *x, std::size_t n, std::size_t p, const MlOptimum *lower,
                                 bool for_selection, MlStartData *start_data)
{
    const MlTolerance tol = for_selection ? kSelectionTolerance : kFullTolerance;
    require_length(n, p + 1);
    const Eigen::Index ip = static_cast<Eigen::Index>(p);
    MlStartData own;
    MlStartData &data = start_data ? *start_data : own;
    // Starts: the Yule-Walker AR fit (always stationary) with several noise
    // ratios, and the lower order's optimum extended by r_p = 0 (the same
    // model, so the same likelihood) when given.
    if (data.autocovariance.size() < ip + 1)
        data.autocovariance = autocovariance_biased(x, n, std::max<std::size_t>(p, 10));
    if (!(data.autocovariance[0] > 0.0))
        fail(ErrorKind::bad_data, "series has zero variance");
    const Eigen::VectorXd yw_a = reflection_to_ar(levinson_durbin(data.autocovariance.head(ip + 1), p).reflection);
    Eigen::VectorXd r0;
    if (!ar_to_reflection(yw_a, r0))
        r0 = Eigen::VectorXd::Zero(ip);
    r0 = r0.cwiseMax(-0.99).cwiseMin(0.99);
    std::vector<Eigen::VectorXd> starts;
    for (double ratio : {0.01, 0.3, 3.0}) {
        Eigen::VectorXd theta0(ip + 1);
        theta0.head(ip) = r0.array().atanh().matrix();
        theta0[ip] = std::log(ratio);
        starts.push_back(theta0);
    }
    const bool warm = lower && lower->theta.size() == ip;
    if (warm) {
        Eigen::VectorXd theta0(ip + 1);
        theta0.head(ip - 1) = lower->theta.head(ip - 1);
        theta0[ip - 1] = 0.0;
        theta0[ip] = lower->theta[ip - 1];
        starts.push_back(theta0);
    }
    const bool whittle = n >= kWhittleFrom;
    if (whittle && data.power.empty()) {
        data.power = welch_spectrum(x, n, kWelchSegment);
        data.phasors = welch_phasors(kWelchSegment);
    }
    const std::vector<double> &power = data.power;
    const std::vector<std::complex<double>> &phasors = data.phasors;
    MinimizeResult best;
    best.value = std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd &theta0 : starts) {
        MinimizeResult res;
        if (whittle) {
            res = minimize_bfgs([&](const Eigen::VectorXd &t) { return whittle_objective(power, phasors, t, ip); },
                                theta0, 400, 1e-14, 1e-9);
            res.value = concentrated_negloglik_per_sample(x, n, res.x, ip); // compared on the exact likelihood
        } else {
            res = minimize_ml(x, n, ip, theta0, Eigen::MatrixXd(), tol);
        }
        if (std::isfinite(res.value) && res.value < best.value)
            best = res;
    }
    // The lower order's optimum is a candidate as it stands, so that the
    // likelihood never falls as the order rises (the models are nested).
    if (whittle && warm) {
        const double v = concentrated_negloglik_per_sample(x, n, starts.back(), ip);
        if (std::isfinite(v) && v < best.value) {
            best.x = starts.back();
            best.value = v;
            // The lower order's final inverse Hessian, with r_p uncorrelated
            // and of unit scale: the refinement's start should the Whittle
            // Hessian below not be positive definite there.
            const Eigen::MatrixXd &H = lower->inverse_hessian;
            best.inverse_hessian = Eigen::MatrixXd::Identity(ip + 1, ip + 1);
            if (H.rows() == ip && H.cols() == ip) {
                std::vector<Eigen::Index> to;
                for (Eigen::Index i = 0; i < ip - 1; ++i)
                    to.push_back(i);
                to.push_back(ip);
                for (Eigen::Index i = 0; i < ip; ++i)
                    for (Eigen::Index j = 0; j < ip; ++j)
                        best.inverse_hessian(to[static_cast<std::size_t>(i)], to[static_cast<std::size_t>(j)]) = H(i, j);
            }
        }
    }
    if (!std::isfinite(best.value))
        fail(ErrorKind::numerical, "ML: likelihood could not be evaluated at any start point");
    if (whittle) {
        // The Whittle objective's Hessian at the start point (central
        // differences: cheap on the spectrum) predicts the exact one's better
        // than the BFGS approximation a run ends with.
        auto w = [&](const Eigen::VectorXd &t) { return whittle_objective(power, phasors, t, ip); };
        const Eigen::MatrixXd H = numerical_hessian(w, best.x, Eigen::VectorXd::Constant(ip + 1, 1e-4));
        Eigen::LLT<Eigen::MatrixXd> llt(H);
        if (H.allFinite() && llt.info() == Eigen::Success)
            best.inverse_hessian = llt.solve(Eigen::MatrixXd::Identity(ip + 1, ip + 1));
        best = minimize_ml(x, n, ip, best.x, best.inverse_hessian, tol);
    }
    return optimum_of(x, n, ip, best);
}

MlOptimum refine_max_likelihood(const double *x, std::size_t n, const MlOptimum &opt)
{
    const Eigen::Index ip = opt.a.size();
    return optimum_of(x, n, ip, minimize_ml(x, n, ip, opt.theta, opt.inverse_hessian, kFullTolerance));
}

ArFit max_likelihood(const double *x, std::size_t n, std::size_t p)
{
    return max_likelihood_fit(x, n, max_likelihood_optimum(x, n, p, nullptr, false));
}

ArFit max_likelihood_fit(const double *x, std::size_t n, const MlOptimum &opt)
{
    const Eigen::Index ip = opt.a.size();
    ArFit fit;
    fit.a = opt.a;
    fit.var_w = opt.var_w;
    fit.var_v = opt.var_v;
    fit.nobs = static_cast<double>(n);
    fit.free_parameters = static_cast<double>(ip) + 2.0;
    fit.residuals.resize(n);
    fit.loglik = kalman_ar(fit.a, fit.var_w, fit.var_v, x, n, nullptr, nullptr, fit.residuals.data()).loglik;

    // Standard errors: inverse of the observed information, the Hessian of
    // -lnL in psi = (a, ln var_w, ln var_v), mapped to (a, var_w, var_v) by
    // the delta method (Jacobian diag(1, .., 1, var_w, var_v)). Log variances
    // keep the finite-difference steps inside the domain and scaled to the
    // parameter whatever its size. The Hessian is the central difference of
    // the filter's exact gradient (kalman_ar_gradient), steps of 1e-3: 2(p + 2)
    // passes with derivatives instead of the 2(p + 2)^2 or so likelihood
    // passes of second differences of lnL (289 at AR(10), half the time of a
    // 6e6-sample identification). The two agree to 1.3-1.9e-5 relative (an
    // AR(4) + noise record of 2e4 samples), within either one's O(h^2) error.
    Eigen::VectorXd psi(ip + 2);
    const double h = 1e-3;
    psi.head(ip) = fit.a;
    psi[ip] = std::log(fit.var_w);
    psi[ip + 1] = std::log(std::max(fit.var_v, 1e-300));
    // -lnL = (n ln 2 pi + n u + L + S / var_w) / 2 with u = ln var_w, S and L
    // the filter's sums at unit var_w and ratio lambda = var_v / var_w =
    // exp(w - u), w = ln var_v; false where psi leaves the stationary region.
    auto gradient = [&](const Eigen::VectorXd &v, Eigen::VectorXd &g) {
        if (!ar_is_stationary(v.head(ip)))
            return false;
        const double var_w = std::exp(v[ip]), lambda = std::exp(v[ip + 1] - v[ip]);
        const KalmanSumsGradient kg = kalman_ar_gradient(v.head(ip), lambda, x, n);
        const Eigen::VectorXd d = 0.5 * (kg.d_log_f + kg.d_e2_over_f / var_w); // by (a, lambda)
        g.resize(ip + 2);
        g.head(ip) = d.head(ip);
        g[ip] = 0.5 * (static_cast<double>(n) - kg.sums.sum_e2_over_f / var_w) - lambda * d[ip];
        g[ip + 1] = lambda * d[ip];
        return g.allFinite();
    };
    fit.a_se = Eigen::VectorXd::Constant(ip, kNaN);
    fit.var_w_se = fit.var_v_se = kNaN;
    if (fit.var_v > 0.0) {
        Eigen::MatrixXd H(ip + 2, ip + 2);
        bool finite = true;
        Eigen::VectorXd v = psi, gp, gm;
        for (Eigen::Index i = 0; i < ip + 2 && finite; ++i) {
            v[i] = psi[i] + h;
            finite = gradient(v, gp);
            v[i] = psi[i] - h;
            finite = finite && gradient(v, gm);
            v[i] = psi[i];
            if (finite)
                H.col(i) = (gp - gm) / (2.0 * h);
        }
        if (finite) {
            H = (0.5 * (H + H.transpose())).eval();
            Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
            if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all()) {
                const Eigen::MatrixXd cov = ldlt.solve(Eigen::MatrixXd::Identity(ip + 2, ip + 2));
                fit.a_se = cov.diagonal().head(ip).cwiseSqrt();
                fit.var_w_se = fit.var_w * std::sqrt(cov(ip, ip));
                fit.var_v_se = fit.var_v * std::sqrt(cov(ip + 1, ip + 1));
            }
        }
    }
    return fit;
}

} // namespace gyrf::core
