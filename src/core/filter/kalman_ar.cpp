#include "filter/kalman_ar.hpp"

#include "util/error.hpp"
#include "util/two_halves.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

namespace gyrf::core {

namespace {
// The autocovariance equations of the AR(p), M gamma = var_w e_0 with
// M = I - sum_i a_i S_i (S_i(k, |k - i|) = 1), factored; throws numerical when
// M is singular.
Eigen::FullPivLU<Eigen::MatrixXd> autocovariance_system(const Eigen::VectorXd &a)
{
    const Eigen::Index p = a.size();
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(p + 1, p + 1);
    for (Eigen::Index k = 0; k <= p; ++k)
        for (Eigen::Index i = 1; i <= p; ++i)
            M(k, std::abs(k - i)) -= a[i - 1];
    Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
    if (!lu.isInvertible())
        fail(ErrorKind::numerical, "autocovariance system of the AR model is singular");
    return lu;
}
} // namespace

Eigen::VectorXd ar_autocovariance(const Eigen::VectorXd &a, double var_w, std::size_t lags)
{
    const Eigen::Index p = a.size();
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p + 1);
    rhs[0] = var_w;
    Eigen::VectorXd g = autocovariance_system(a).solve(rhs);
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

CompanionStateSpace companion_state_space(const Eigen::VectorXd &a, double var_w)
{
    const Eigen::Index p = a.size();
    CompanionStateSpace m;
    m.A = companion_matrix(a);
    m.Q = Eigen::MatrixXd::Zero(p, p);
    m.Q(0, 0) = var_w;
    m.C = Eigen::RowVectorXd::Zero(p);
    m.C(0) = 1.0;
    return m;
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

namespace {
// The steady-state stretch of the filter in state form, for the runs that
// output the filtered state or the innovations (the likelihood alone runs
// the ARMA form, steady_stretch_arma, below). The state lives in a sliding window of one buffer: each step
// writes the new predicted z in front of the previous state instead of
// shifting p values, and the window moves back to the buffer's end once
// every kWindow steps. Sums are accumulated in the same order as the
// transient loop (e^2/f per step); ln f, constant here, is added once.
constexpr std::size_t kWindow = 4096;

// P > 0: the order fixed at compile time (the small orders, whose loops the
// compiler then unrolls); P = 0: any order.
template <std::size_t P>
void steady_stretch(const Eigen::VectorXd &a, const Eigen::VectorXd &gain, double f, const Eigen::VectorXd &x_start,
                    const double *y, std::size_t begin, std::size_t n, double z_sd_value, double *z, double *z_sd,
                    double *std_innovation, KalmanSums &sums)
{
    const std::size_t p = P > 0 ? P : static_cast<std::size_t>(a.size());
    std::vector<double> buf(kWindow + p);
    std::size_t h = kWindow; // state x[i] = buf[h + i]
    for (std::size_t i = 0; i < p; ++i)
        buf[h + i] = x_start[static_cast<Eigen::Index>(i)];
    const double *ad = a.data();
    const double *kd = gain.data();
    const double inv_f = 1.0 / f, inv_sqrt_f = 1.0 / std::sqrt(f);
    double sum_e2_over_f = sums.sum_e2_over_f;
    for (std::size_t k = begin; k < n; ++k) {
        if (h == 0) {
            for (std::size_t i = 0; i < p; ++i)
                buf[kWindow + i] = buf[i];
            h = kWindow;
        }
        const double *x = buf.data() + h;
        double pred = 0.0;
        for (std::size_t i = 0; i < p; ++i)
            pred += ad[i] * x[i];
        --h;
        double *xn = buf.data() + h; // xn[i + 1] = x[i] already: the shift
        xn[0] = pred;
        const double e = y[k] - pred;
        for (std::size_t i = 0; i < p; ++i)
            xn[i] += kd[i] * e;
        sum_e2_over_f += e * e * inv_f;
        if (z)
            z[k] = xn[0];
        if (z_sd)
            z_sd[k] = z_sd_value;
        if (std_innovation)
            std_innovation[k] = e * inv_sqrt_f;
    }
    sums.sum_e2_over_f = sum_e2_over_f;
    sums.sum_log_f += static_cast<double>(n - begin) * std::log(f);
}
// A long steady stretch runs as two halves in two threads. The second half
// starts from a zero state `warm` steps before its first counted step: the
// steady filter's state error then shrinks by the closed-loop matrix
// (I - K e0') A at every step, and `warm` is set so that it (and the
// derivative states' error, which carries one more factor of the step count)
// falls below e^-60 of where it began, far under the doubles' rounding: the
// sums are those of one pass to rounding. The split depends on the record and
// the model only, never on the machine's cores (with one core the halves run
// one after the other), so that the result does not either.
struct SteadySplit {
    bool split = false;
    std::size_t mid = 0, warm = 0;
};

// Steps after which a start error of the steady filter has shrunk below
// e^-60 of where it began (with 64 + p more for the factor of the step count
// the derivative states carry): 60 / -ln rho, rho the spectral radius of the
// closed loop (I - K e0') A. 0 when the loop is not stable.
std::size_t warm_up_steps(const Eigen::VectorXd &a, const Eigen::VectorXd &gain)
{
    const Eigen::MatrixXd A = companion_matrix(a);
    const Eigen::MatrixXd M = A - gain * A.row(0);
    const double rho = M.eigenvalues().cwiseAbs().maxCoeff();
    if (!(rho < 1.0))
        return 0;
    const double warm = rho > 0.0 ? 60.0 / -std::log(rho) + 64.0 : 64.0;
    if (!(warm < 1e12))
        return 0;
    return static_cast<std::size_t>(std::ceil(warm)) + static_cast<std::size_t>(a.size());
}

SteadySplit plan_split(std::size_t warm, std::size_t begin, std::size_t n)
{
    constexpr std::size_t kSplitFrom = std::size_t{1} << 17;
    SteadySplit s;
    if (warm == 0 || n <= begin || n - begin < kSplitFrom)
        return s;
    const std::size_t half = (n - begin) / 2;
    if (!(warm < half / 4))
        return s;
    s.split = true;
    s.mid = begin + half;
    s.warm = warm;
    return s;
}

// Dispatch on the order: 1..10 (the orders selection searches by default)
// compiled with fixed loops, which the compiler unrolls; the generic loop
// took a third more time at orders 5..10.
template <typename F>
void with_order(std::size_t p, F &&body)
{
    switch (p) {
    case 1: body(std::integral_constant<std::size_t, 1>{}); break;
    case 2: body(std::integral_constant<std::size_t, 2>{}); break;
    case 3: body(std::integral_constant<std::size_t, 3>{}); break;
    case 4: body(std::integral_constant<std::size_t, 4>{}); break;
    case 5: body(std::integral_constant<std::size_t, 5>{}); break;
    case 6: body(std::integral_constant<std::size_t, 6>{}); break;
    case 7: body(std::integral_constant<std::size_t, 7>{}); break;
    case 8: body(std::integral_constant<std::size_t, 8>{}); break;
    case 9: body(std::integral_constant<std::size_t, 9>{}); break;
    case 10: body(std::integral_constant<std::size_t, 10>{}); break;
    default: body(std::integral_constant<std::size_t, 0>{}); break;
    }
}

// The steady filter as an ARMA recursion. With the gain fixed, the map from
// y to the innovations is a fixed rational filter of the AR + noise model's
// innovations form: theta(B) e = phi(B) y with phi(B) = 1 - sum a_i B^i and
// theta(B) = 1 + sum theta_j B^j = det(I - B M), M the closed loop
// (I - K e0') A (Harvey 1989, section 3.4: AR(p) + white noise is an
// ARMA(p, p)). From any state at step k0 the filter's innovations satisfy it
// exactly from k0 + p on (Cayley-Hamilton on M), so after p steps of the
// state recursion the hot loop needs two short dot products per sample, whose
// terms are independent of the previous innovation but one: its chain of
// dependent operations is one multiply-add long, where the state recursion's
// is the p-term dot product's. The gradient then costs O(p) per sample too:
// differentiating theta(B) e = phi(B) y gives
//   d e / d a_i = -u_{k-i} - sum_j (d theta_j / d a_i) w_{k-j},
//   d e / d var_v = - sum_j (d theta_j / d var_v) w_{k-j},
// with u = y / theta(B) and w = e / theta(B), so sum e de needs only the
// lagged cross products of e with u and with w (where the forward-mode
// recursion carries p + 1 derivative states of p entries each). u and w start
// from zero, which adds a solution of theta(B) g = 0: it decays as the
// closed loop's eigenvalues, and the sums are counted only after a warm-up
// that leaves it below e^-60 of its start (steps before are the forward-mode
// recursion's).
struct SteadyArma {
    Eigen::VectorXd theta;   // theta_1..theta_p
    Eigen::MatrixXd d_theta; // d theta_j / d psi_m, p x (p + 1); empty without derivatives
};

// theta (and, with dK, its derivatives) from the steady filter's impulse
// response h_0..h_p (with its derivatives by the same forward-mode step as
// the stretch): phi = theta * h up to degree p, so
// theta_j = phi_j - sum_{i<j} theta_i h_{j-i}.
SteadyArma steady_arma(const Eigen::VectorXd &a, const Eigen::VectorXd &K, const Eigen::MatrixXd *dK)
{
    const Eigen::Index p = a.size(), q = p + 1;
    const bool grad = dK != nullptr;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p), h(p + 1);
    Eigen::MatrixXd dx = Eigen::MatrixXd::Zero(p, q), dh = Eigen::MatrixXd::Zero(p + 1, q);
    for (Eigen::Index j = 0; j <= p; ++j) {
        const double pred = a.dot(x);
        Eigen::RowVectorXd dpred(q);
        if (grad) {
            dpred = a.transpose() * dx;
            dpred.head(p) += x.transpose(); // d(a'x)/d a_m = x_m
        }
        const double e = (j == 0 ? 1.0 : 0.0) - pred;
        h[j] = e;
        for (Eigen::Index i = p - 1; i >= 1; --i)
            x[i] = x[i - 1];
        x[0] = pred;
        x += K * e;
        if (grad) {
            dh.row(j) = -dpred;
            for (Eigen::Index i = p - 1; i >= 1; --i)
                dx.row(i) = dx.row(i - 1);
            dx.row(0) = dpred;
            dx += *dK * e - K * dpred; // d(K e) = dK e + K de, de = -dpred
        }
    }
    SteadyArma s;
    Eigen::VectorXd th(p + 1);
    Eigen::MatrixXd dth = Eigen::MatrixXd::Zero(p + 1, q);
    th[0] = 1.0;
    for (Eigen::Index j = 1; j <= p; ++j) {
        double v = -a[j - 1];
        for (Eigen::Index i = 0; i < j; ++i)
            v -= th[i] * h[j - i];
        th[j] = v;
        if (grad) {
            Eigen::RowVectorXd dv = Eigen::RowVectorXd::Zero(q);
            dv[j - 1] = -1.0; // d phi_j / d a_j
            for (Eigen::Index i = 0; i < j; ++i)
                dv -= dth.row(i) * h[j - i] + th[i] * dh.row(j - i);
            dth.row(j) = dv;
        }
    }
    s.theta = th.tail(p);
    if (grad)
        s.d_theta = dth.bottomRows(p);
    return s;
}

// Sums of the ARMA stretch: sum e^2 and, with derivatives, sum e de / d psi_m.
struct ArmaSums {
    double sum_e2 = 0.0;
    std::vector<double> sum_e_de;
};

// The steady stretch from state x_start at `begin` by the ARMA recursion (the
// state recursion for its first p steps), summing from count_from on. With
// Grad, u and w are run too and the lagged cross products give sum e de.
// Blocks of kBlock samples: phi(B) y and the cross products are vector loops
// over a block, the three recursions share one scalar loop.
template <std::size_t P, bool Grad>
void steady_stretch_arma(const Eigen::VectorXd &a, const Eigen::VectorXd &K, const SteadyArma &arma,
                         const Eigen::VectorXd &x_start, const double *y, std::size_t begin, std::size_t n,
                         std::size_t count_from, ArmaSums &out)
{
    constexpr std::size_t kBlock = 2048;
    const std::size_t p = P > 0 ? P : static_cast<std::size_t>(a.size());
    count_from = std::max(count_from, begin);
    const double *ad = a.data();
    const double *th = arma.theta.data();
    // e, u, w of a block at [p, p + len), the last p of the block before at [0, p)
    std::vector<double> eb(p + kBlock, 0.0), ub, wb, v(kBlock);
    if (Grad) {
        ub.assign(p + kBlock, 0.0);
        wb.assign(p + kBlock, 0.0);
    }
    std::vector<double> cu(p + 1, 0.0), cw(p + 1, 0.0); // cu[i] = sum e_k u_{k-i}
    double sum_e2 = 0.0;
    // The state recursion's first p steps.
    std::vector<double> x(x_start.data(), x_start.data() + p);
    const std::size_t head_end = std::min(n, begin + p);
    for (std::size_t k = begin; k < n;) {
        const std::size_t len = std::min(kBlock, n - k);
        double *E = eb.data() + p;
        std::size_t t0 = 0;
        for (; t0 < len && k + t0 < head_end; ++t0) {
            double pred = 0.0;
            for (std::size_t i = 0; i < p; ++i)
                pred += ad[i] * x[i];
            const double e = y[k + t0] - pred;
            for (std::size_t i = p; i > 1; --i)
                x[i - 1] = x[i - 2];
            x[0] = pred;
            for (std::size_t i = 0; i < p; ++i)
                x[i] += K[static_cast<Eigen::Index>(i)] * e;
            E[t0] = e;
        }
        // phi(B) y over the rest of the block (every y_{k-i} is at or after begin)
        for (std::size_t t = t0; t < len; ++t)
            v[t] = y[k + t];
        for (std::size_t i = 0; i < p; ++i) {
            const double ai = ad[i];
            const double *yi = y + k - 1 - i;
#pragma omp simd
            for (std::size_t t = t0; t < len; ++t)
                v[t] -= ai * yi[t];
        }
        if (!Grad) {
            for (std::size_t t = t0; t < len; ++t) {
                double s = v[t];
                for (std::size_t j = p; j >= 2; --j) // the term in the latest e last
                    s -= th[j - 1] * E[t - j];
                E[t] = s - th[0] * E[t - 1];
            }
        } else {
            double *U = ub.data() + p, *Wv = wb.data() + p;
            for (std::size_t t = 0; t < t0; ++t) { // u and w beside the state steps
                double su = y[k + t], sw = E[t];
                for (std::size_t j = p; j >= 1; --j) {
                    su -= th[j - 1] * U[t - j];
                    sw -= th[j - 1] * Wv[t - j];
                }
                U[t] = su;
                Wv[t] = sw;
            }
            for (std::size_t t = t0; t < len; ++t) {
                double s = v[t], su = y[k + t], sw = 0.0;
                for (std::size_t j = p; j >= 2; --j) {
                    s -= th[j - 1] * E[t - j];
                    su -= th[j - 1] * U[t - j];
                    sw -= th[j - 1] * Wv[t - j];
                }
                const double e = s - th[0] * E[t - 1];
                E[t] = e;
                U[t] = su - th[0] * U[t - 1];
                Wv[t] = e + sw - th[0] * Wv[t - 1];
            }
        }
        // The sums over the block's counted part.
        const std::size_t c0 = count_from > k ? std::min(len, count_from - k) : 0;
        double s2 = 0.0;
#pragma omp simd reduction(+ : s2)
        for (std::size_t t = c0; t < len; ++t)
            s2 += E[t] * E[t];
        sum_e2 += s2;
        if (Grad) {
            const double *U = ub.data() + p, *Wv = wb.data() + p;
            for (std::size_t i = 1; i <= p; ++i) {
                double su = 0.0, sw = 0.0;
#pragma omp simd reduction(+ : su, sw)
                for (std::size_t t = c0; t < len; ++t) {
                    su += E[t] * U[t - i];
                    sw += E[t] * Wv[t - i];
                }
                cu[i] += su;
                cw[i] += sw;
            }
        }
        // Keep the block's last p values as the next block's history (a block
        // shorter than p only occurs at the record's end).
        if (len >= p) {
            std::copy(eb.begin() + static_cast<std::ptrdiff_t>(len), eb.begin() + static_cast<std::ptrdiff_t>(len + p),
                      eb.begin());
            if (Grad) {
                std::copy(ub.begin() + static_cast<std::ptrdiff_t>(len),
                          ub.begin() + static_cast<std::ptrdiff_t>(len + p), ub.begin());
                std::copy(wb.begin() + static_cast<std::ptrdiff_t>(len),
                          wb.begin() + static_cast<std::ptrdiff_t>(len + p), wb.begin());
            }
        }
        k += len;
    }
    out.sum_e2 += sum_e2;
    if (Grad) {
        const std::size_t q = p + 1;
        out.sum_e_de.resize(q, 0.0);
        for (std::size_t m = 0; m < q; ++m) {
            double s = m < p ? -cu[m + 1] : 0.0;
            for (std::size_t j = 1; j <= p; ++j)
                s -= arma.d_theta(static_cast<Eigen::Index>(j - 1), static_cast<Eigen::Index>(m)) * cw[j];
            out.sum_e_de[m] += s;
        }
    }
}

} // namespace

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
    std::size_t k = 0;
    for (; k < n; ++k) {
        predict_state(a, x);
        predict_covariance(a, var_w, P, Pp, aP);
        const double f = Pp(0, 0) + var_v;
        K = Pp.col(0) / f;
        const double e = y[k] - x[0];
        x += K * e;
        Pold = P;
        P.noalias() = Pp - K * Pp.row(0);
        sums.sum_e2_over_f += e * e / f;
        sums.sum_log_f += std::log(f);
        if (z)
            z[k] = x[0];
        if (z_sd)
            z_sd[k] = std::sqrt(std::max(P(0, 0), 0.0));
        if (std_innovation)
            std_innovation[k] = e / std::sqrt(f);
        // Once converged, P (and so K, f) no longer change: the rest of the
        // record runs on the steady gain.
        const double scale = P.cwiseAbs().maxCoeff();
        if (k > static_cast<std::size_t>(p) && (P - Pold).cwiseAbs().maxCoeff() <= 1e-15 * scale) {
            predict_covariance(a, var_w, P, Pp, aP);
            const double f_steady = Pp(0, 0) + var_v;
            const Eigen::VectorXd gain = Pp.col(0) / f_steady;
            const double sd = std::sqrt(std::max(P(0, 0), 0.0));
            if (!z && !z_sd && !std_innovation) { // the likelihood alone: the ARMA recursion
                const SteadySplit split = plan_split(warm_up_steps(a, gain), k + 1, n);
                const SteadyArma arma = steady_arma(a, gain, nullptr);
                ArmaSums first, later;
                with_order(static_cast<std::size_t>(p), [&](auto order) {
                    constexpr std::size_t P = decltype(order)::value;
                    if (!split.split) {
                        steady_stretch_arma<P, false>(a, gain, arma, x, y, k + 1, n, k + 1, first);
                        return;
                    }
                    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(p);
                    run_halves([&] { steady_stretch_arma<P, false>(a, gain, arma, x, y, k + 1, split.mid, k + 1, first); },
                               [&] {
                                   steady_stretch_arma<P, false>(a, gain, arma, zero, y, split.mid - split.warm, n,
                                                                 split.mid, later);
                               });
                });
                sums.sum_e2_over_f += (first.sum_e2 + later.sum_e2) / f_steady;
                sums.sum_log_f += static_cast<double>(n - k - 1) * std::log(f_steady);
                break;
            }
            with_order(static_cast<std::size_t>(p), [&](auto order) {
                constexpr std::size_t P = decltype(order)::value;
                steady_stretch<P>(a, gain, f_steady, x, y, k + 1, n, sd, z, z_sd, std_innovation, sums);
            });
            break;
        }
    }
    sums.loglik = -0.5 * (static_cast<double>(n) * kLog2Pi + sums.sum_log_f + sums.sum_e2_over_f);
    return sums;
}

namespace {
// gamma(0..p) of the AR(p) at var_w = 1 and d gamma / d a_i as column i - 1:
// M gamma = e_0 (autocovariance_system), so M d gamma / d a_i = S_i gamma,
// whose k-th entry is gamma(|k - i|).
void autocovariance_and_derivatives(const Eigen::VectorXd &a, Eigen::VectorXd &gamma, Eigen::MatrixXd &d_gamma)
{
    const Eigen::Index p = a.size();
    const Eigen::FullPivLU<Eigen::MatrixXd> lu = autocovariance_system(a);
    gamma = lu.solve(Eigen::VectorXd::Unit(p + 1, 0));
    d_gamma.resize(p + 1, p);
    Eigen::VectorXd w(p + 1);
    for (Eigen::Index i = 1; i <= p; ++i) {
        for (Eigen::Index k = 0; k <= p; ++k)
            w[k] = gamma[std::abs(k - i)];
        d_gamma.col(i - 1) = lu.solve(w);
    }
}

// The steady stretch with derivatives: rows of the sliding buffer hold
// [x_i, d x_i / d psi_0 .. d psi_p] (width 1 + q), the same window trick as
// steady_stretch. gain_rows(i, c) multiplies the innovation e in row i,
// column c: [K_i, dK_i / d psi].
template <std::size_t P>
void steady_stretch_gradient(const Eigen::VectorXd &a, const Eigen::VectorXd &K, const Eigen::MatrixXd &gain_rows,
                             double f, const Eigen::VectorXd &df, const Eigen::VectorXd &x_start,
                             const Eigen::MatrixXd &dx_start, const double *y, std::size_t begin, std::size_t n,
                             KalmanSumsGradient &out)
{
    const std::size_t p = P > 0 ? P : static_cast<std::size_t>(a.size()), q = p + 1, W = 1 + q;
    std::vector<double> buf((kWindow + p) * W);
    std::size_t h = kWindow;
    for (std::size_t i = 0; i < p; ++i) {
        const auto ii = static_cast<Eigen::Index>(i);
        buf[(h + i) * W] = x_start[ii];
        for (std::size_t m = 0; m < q; ++m)
            buf[(h + i) * W + 1 + m] = dx_start(ii, static_cast<Eigen::Index>(m));
    }
    std::vector<double> G(p * W), pred(W), t(W, 0.0), sum_e_de(q, 0.0);
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t c = 0; c < W; ++c)
            G[i * W + c] = gain_rows(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c));
    const double *ad = a.data();
    const double *kd = K.data();
    double sum_e2 = 0.0;
    for (std::size_t k = begin; k < n; ++k) {
        if (h == 0) {
            for (std::size_t i = 0; i < p * W; ++i)
                buf[kWindow * W + i] = buf[i];
            h = kWindow;
        }
        const double *cur = buf.data() + h * W;
        double *pr = pred.data();
        for (std::size_t c = 0; c < W; ++c)
            pr[c] = 0.0;
        for (std::size_t i = 0; i < p; ++i) {
            const double ai = ad[i];
            const double *ci = cur + i * W;
#pragma omp simd
            for (std::size_t c = 0; c < W; ++c)
                pr[c] += ai * ci[c];
        }
        for (std::size_t m = 0; m < p; ++m) // d(A x)/d a_m = e_0 x_m
            pr[1 + m] += cur[m * W];
        --h;
        double *nw = buf.data() + h * W; // rows 1..p-1 are the old rows 0..p-2
        for (std::size_t c = 0; c < W; ++c)
            nw[c] = pr[c];
        const double e = y[k] - pr[0];
        for (std::size_t c = 1; c < W; ++c)
            t[c] = -pr[c]; // de / d psi
        const double *tt = t.data();
        for (std::size_t i = 0; i < p; ++i) {
            double *row = nw + i * W;
            const double *g = G.data() + i * W;
            const double ki = kd[i];
#pragma omp simd
            for (std::size_t c = 0; c < W; ++c)
                row[c] += e * g[c] + ki * tt[c];
        }
        sum_e2 += e * e;
        for (std::size_t m = 0; m < q; ++m)
            sum_e_de[m] += e * t[1 + m];
    }
    const double count = static_cast<double>(n - begin);
    out.sums.sum_e2_over_f += sum_e2 / f;
    out.sums.sum_log_f += count * std::log(f);
    for (std::size_t m = 0; m < q; ++m) {
        const auto mm = static_cast<Eigen::Index>(m);
        out.d_e2_over_f[mm] += 2.0 * sum_e_de[m] / f - sum_e2 * df[mm] / (f * f);
        out.d_log_f[mm] += count * df[mm] / f;
    }
}
} // namespace

KalmanSumsGradient kalman_ar_gradient(const Eigen::VectorXd &a, double var_v, const double *y, std::size_t n)
{
    const Eigen::Index p = a.size(), q = p + 1;
    static const double kLog2Pi = std::log(2.0 * M_PI);
    Eigen::VectorXd gamma;
    Eigen::MatrixXd d_gamma;
    autocovariance_and_derivatives(a, gamma, d_gamma);
    // Prior: the stationary covariance and its derivatives (none for var_v).
    Eigen::MatrixXd P(p, p);
    std::vector<Eigen::MatrixXd> dP(static_cast<std::size_t>(q), Eigen::MatrixXd::Zero(p, p));
    for (Eigen::Index i = 0; i < p; ++i)
        for (Eigen::Index j = 0; j < p; ++j) {
            P(i, j) = gamma[std::abs(i - j)];
            for (Eigen::Index m = 0; m < p; ++m)
                dP[static_cast<std::size_t>(m)](i, j) = d_gamma(std::abs(i - j), m);
        }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p), xp(p), K(p), df(q), de(q), aP(p), work(p);
    Eigen::MatrixXd dx = Eigen::MatrixXd::Zero(p, q), dxp(p, q), dK(p, q);
    Eigen::MatrixXd Pp(p, p), Pold(p, p);
    std::vector<Eigen::MatrixXd> dPp(static_cast<std::size_t>(q), Eigen::MatrixXd(p, p));
    KalmanSumsGradient out;
    out.d_e2_over_f = Eigen::VectorXd::Zero(q);
    out.d_log_f = Eigen::VectorXd::Zero(q);
    // Pp = A P A' + e0 e0' and dPp = A dP A' + (e0 u' + u e0') with u = A P e_m
    // for the AR coefficient a_m (dA = e0 e_m'). Every product uses the
    // companion structure (predict_covariance: O(p^2) per matrix, no
    // temporaries): on a surface where the filter converges slowly (roots
    // near the unit circle under a large measurement noise, which the
    // optimiser visits on white data at orders 7-10) the whole record runs
    // through this loop, and dense products made it O(p^4) per sample.
    auto predict = [&]() {
        predict_covariance(a, 1.0, P, Pp, aP); // aP = P a
        for (Eigen::Index m = 0; m < q; ++m) {
            Eigen::MatrixXd &d = dPp[static_cast<std::size_t>(m)];
            predict_covariance(a, 0.0, dP[static_cast<std::size_t>(m)], d, work);
            if (m < p) { // u = A P e_m = ((P a)[m], P(0, m), .., P(p - 2, m)), P symmetric
                d(0, 0) += 2.0 * aP[m];
                for (Eigen::Index i = 1; i < p; ++i) {
                    d(0, i) += P(i - 1, m);
                    d(i, 0) += P(i - 1, m);
                }
            }
        }
    };
    auto gains = [&](double &f) {
        f = Pp(0, 0) + var_v;
        K = Pp.col(0) / f;
        for (Eigen::Index m = 0; m < q; ++m) {
            df[m] = dPp[static_cast<std::size_t>(m)](0, 0) + (m == p ? 1.0 : 0.0);
            dK.col(m) = (dPp[static_cast<std::size_t>(m)].col(0) - K * df[m]) / f;
        }
    };
    for (std::size_t k = 0; k < n; ++k) {
        xp = x;
        predict_state(a, xp);
        // dxp = A dx, plus d(A)/d a_m x = x[m] e0.
        dxp.row(0).noalias() = a.transpose() * dx;
        if (p > 1)
            dxp.bottomRows(p - 1) = dx.topRows(p - 1);
        for (Eigen::Index m = 0; m < p; ++m)
            dxp(0, m) += x[m];
        predict();
        double f = 0.0;
        gains(f);
        const double e = y[k] - xp[0];
        de = -dxp.row(0).transpose();
        x = xp + K * e;
        dx.noalias() = dxp + dK * e + K * de.transpose();
        Pold = P;
        // P and every dP are symmetric (predict_covariance keeps them so):
        // the lower triangle is computed, the upper mirrored.
        // Raw column-major pointers: this loop is the cost of a slowly
        // converging run, and Eigen's index checks (on unless NDEBUG) doubled it.
        const double inv_f = 1.0 / f;
        const double *pp = Pp.data();
        double *pm = P.data();
        for (Eigen::Index j = 0; j < p; ++j)
            for (Eigen::Index i = j; i < p; ++i)
                pm[i + j * p] = pm[j + i * p] = pp[i + j * p] - pp[i] * pp[j] * inv_f;
        // dP = dPp - (dPp e0 Pp0' + Pp0 e0' dPp) / f + Pp0 Pp0' df / f^2,
        // with the largest change and entry for the convergence test.
        double d_change = 0.0, d_scale = 0.0;
        for (Eigen::Index m = 0; m < q; ++m) {
            const double *dpp = dPp[static_cast<std::size_t>(m)].data();
            double *d = dP[static_cast<std::size_t>(m)].data();
            const double c = df[m] * inv_f * inv_f;
            for (Eigen::Index j = 0; j < p; ++j) {
                const double pj = pp[j], dj = dpp[j];
                for (Eigen::Index i = j; i < p; ++i) {
                    const double next = dpp[i + j * p] - (dpp[i] * pj + pp[i] * dj) * inv_f + pp[i] * pj * c;
                    d_change = std::max(d_change, std::abs(next - d[i + j * p]));
                    d_scale = std::max(d_scale, std::abs(next));
                    d[i + j * p] = d[j + i * p] = next;
                }
            }
        }
        out.sums.sum_e2_over_f += e * e / f;
        out.sums.sum_log_f += std::log(f);
        for (Eigen::Index m = 0; m < q; ++m) {
            out.d_e2_over_f[m] += 2.0 * e * de[m] / f - e * e * df[m] / (f * f);
            out.d_log_f[m] += df[m] / f;
        }
        // Steady once P and every dP have stopped changing (the derivatives
        // converge at the same geometric rate as P, squared closed-loop
        // pole radius).
        const double scale = P.cwiseAbs().maxCoeff();
        if (k > static_cast<std::size_t>(p) && (P - Pold).cwiseAbs().maxCoeff() <= 1e-15 * scale &&
            d_change <= 1e-14 * d_scale) {
            predict();
            double f_steady = 0.0;
            gains(f_steady);
            Eigen::MatrixXd rows(p, 1 + q);
            rows.col(0) = K;
            rows.rightCols(q) = dK;
            const std::size_t warm = warm_up_steps(a, K), begin = k + 1;
            // The ARMA recursion's u and w start from zero: counted after the
            // warm-up and 2p steps more (the recursion's own reach back), the
            // steps before by the forward-mode recursion.
            const std::size_t arma_warm = warm == 0 ? 0 : warm + 2 * static_cast<std::size_t>(p);
            constexpr std::size_t kArmaFrom = 8192;
            if (arma_warm > 0 && n > begin && n - begin >= std::max(kArmaFrom, 4 * arma_warm)) {
                const std::size_t counted_from = begin + arma_warm;
                const SteadyArma arma = steady_arma(a, K, &dK);
                const SteadySplit split = plan_split(arma_warm, begin, n);
                ArmaSums first, later;
                with_order(static_cast<std::size_t>(p), [&](auto order) {
                    constexpr std::size_t P = decltype(order)::value;
                    steady_stretch_gradient<P>(a, K, rows, f_steady, df, x, dx, y, begin, counted_from, out);
                    if (!split.split) {
                        steady_stretch_arma<P, true>(a, K, arma, x, y, begin, n, counted_from, first);
                        return;
                    }
                    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(p);
                    run_halves(
                        [&] { steady_stretch_arma<P, true>(a, K, arma, x, y, begin, split.mid, counted_from, first); },
                        [&] {
                            steady_stretch_arma<P, true>(a, K, arma, zero, y, split.mid - split.warm, n, split.mid,
                                                         later);
                        });
                });
                const double s2 = first.sum_e2 + later.sum_e2, count = static_cast<double>(n - counted_from);
                out.sums.sum_e2_over_f += s2 / f_steady;
                out.sums.sum_log_f += count * std::log(f_steady);
                for (Eigen::Index m = 0; m < q; ++m) {
                    const auto mm = static_cast<std::size_t>(m);
                    const double s_e_de = first.sum_e_de[mm] + (later.sum_e_de.empty() ? 0.0 : later.sum_e_de[mm]);
                    out.d_e2_over_f[m] += 2.0 * s_e_de / f_steady - s2 * df[m] / (f_steady * f_steady);
                    out.d_log_f[m] += count * df[m] / f_steady;
                }
                break;
            }
            // A stretch too short for the ARMA form's warm-up (never one long
            // enough to split: that needs the warm-up under an eighth of it).
            with_order(static_cast<std::size_t>(p), [&](auto order) {
                constexpr std::size_t P = decltype(order)::value;
                steady_stretch_gradient<P>(a, K, rows, f_steady, df, x, dx, y, k + 1, n, out);
            });
            break;
        }
    }
    out.sums.loglik = -0.5 * (static_cast<double>(n) * kLog2Pi + out.sums.sum_log_f + out.sums.sum_e2_over_f);
    return out;
}

} // namespace gyrf::core
