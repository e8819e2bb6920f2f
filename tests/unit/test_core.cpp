// Unit tests of core pieces against closed forms and brute-force references.
#include "util/fast_exp.hpp"
#include "ar/diagnostics.hpp"
#include "ar/estimators.hpp"
#include "ar/pretreat.hpp"
#include "filter/kalman_ar.hpp"
#include "allan/confidence.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

// cmocka last: it defines a fail() macro that would clash with the C++ headers.
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <csetjmp>
extern "C" {
#include <cmocka.h>
}

using namespace gyrf::core;

namespace {

double brute_median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The Hampel rule written the obvious way: sort each window.
std::vector<std::size_t> brute_hampel(const std::vector<double> &x, std::size_t h, double t)
{
    const std::size_t n = x.size();
    std::vector<double> dev(n);
    const double gmed = brute_median(x);
    for (std::size_t i = 0; i < n; ++i)
        dev[i] = std::abs(x[i] - gmed);
    const double gmad = brute_median(dev);
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t lo = i >= h ? i - h : 0, hi = std::min(n, i + h + 1);
        std::vector<double> w(x.begin() + static_cast<std::ptrdiff_t>(lo), x.begin() + static_cast<std::ptrdiff_t>(hi));
        const double med = brute_median(w);
        for (double &v : w)
            v = std::abs(v - med);
        double mad = brute_median(w);
        if (mad == 0.0)
            mad = gmad;
        if (mad > 0.0 && std::abs(x[i] - med) > t * 1.4826 * mad)
            out.push_back(i);
    }
    return out;
}

} // namespace

// exp_nonpositive against libm's exp: within 2 ulp on [-708, 0], exp(-708) below.
static void test_fast_exp_matches_libm(void **)
{
    double worst = 0.0;
    for (int i = 0; i <= 2000000; ++i) {
        const double x = -708.0 * i / 2000000.0 - (i % 7) * 1e-9;
        if (x < -708.0)
            continue;
        const double ref = std::exp(x), got = gyrf::core::exp_nonpositive(x);
        const double ulp = std::nextafter(ref, INFINITY) - ref;
        worst = std::max(worst, std::abs(got - ref) / ulp);
    }
    std::printf("# exp_nonpositive: worst %.2f ulp over 2e6 points of [-708, 0]\n", worst);
    assert_true(worst <= 2.0);
    assert_true(gyrf::core::exp_nonpositive(0.0) == 1.0);
    assert_true(gyrf::core::exp_nonpositive(-709.0) == std::exp(-708.0) || gyrf::core::exp_nonpositive(-709.0) < 4e-308);
    assert_true(gyrf::core::exp_nonpositive(-1e300) < 4e-308);
}

static void test_hampel_matches_brute_force(void **)
{
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int trial = 0; trial < 4; ++trial) {
        std::vector<double> x(3000);
        for (double &v : x)
            v = trial % 2 ? std::round(2.0 * g(rng)) : g(rng); // odd trials: quantised, many ties
        for (int k = 0; k < 30; ++k)
            x[(static_cast<std::size_t>(k) * 97 + 13) % x.size()] += (k % 2 ? -1 : 1) * (3.0 + k);
        const std::size_t h = trial < 2 ? 25 : 4;
        const double t = trial < 2 ? 4.0 : 3.0;
        const std::vector<std::size_t> want = brute_hampel(x, h, t);
        const OutlierScan got = hampel_outliers(x, h, t);
        assert_int_equal(got.indices.size(), want.size());
        for (std::size_t i = 0; i < want.size(); ++i)
            assert_int_equal(got.indices[i], want[i]);
        assert_true(want.size() >= 20); // the spikes are there to be found
    }
}

static void test_autocovariance_closed_forms(void **)
{
    // AR(1): gamma_0 = s2 / (1 - a^2), gamma_k = a^k gamma_0.
    Eigen::VectorXd a1(1);
    a1 << 0.8;
    const Eigen::VectorXd g1 = ar_autocovariance(a1, 2.0, 4);
    assert_true(std::abs(g1[0] - 2.0 / (1 - 0.64)) < 1e-12);
    assert_true(std::abs(g1[3] - std::pow(0.8, 3) * g1[0]) < 1e-12);
    // AR(2) (Box & Jenkins 1976, eq. 3.2.20): gamma_0 = (1 - a2) s2 / ((1 + a2)((1 - a2)^2 - a1^2)),
    // rho_1 = a1 / (1 - a2).
    Eigen::VectorXd a2(2);
    a2 << 0.5235, -0.2411;
    const Eigen::VectorXd g2 = ar_autocovariance(a2, 1.0, 3);
    const double g0 = (1 - a2[1]) / ((1 + a2[1]) * ((1 - a2[1]) * (1 - a2[1]) - a2[0] * a2[0]));
    assert_true(std::abs(g2[0] - g0) < 1e-12);
    assert_true(std::abs(g2[1] / g2[0] - a2[0] / (1 - a2[1])) < 1e-12);
}

static void test_reflection_round_trip(void **)
{
    Eigen::VectorXd r(5);
    r << 0.9, -0.5, 0.3, -0.2, 0.1;
    const Eigen::VectorXd a = reflection_to_ar(r);
    assert_true(ar_is_stationary(a));
    Eigen::VectorXd back;
    assert_true(ar_to_reflection(a, back));
    assert_true((back - r).cwiseAbs().maxCoeff() < 1e-12);
    // AR(1): the reflection coefficient is the coefficient.
    Eigen::VectorXd one(1);
    one << 0.3;
    assert_true(reflection_to_ar(one)[0] == 0.3);
    // A non-stationary model has some |r| >= 1.
    Eigen::VectorXd bad(2);
    bad << 1.5, -0.2;
    assert_false(ar_to_reflection(bad, back));
    assert_false(ar_is_stationary(bad));
}

static void test_kalman_scalar_closed_form(void **)
{
    // AR(1) with one observation: prior var P0 = q / (1 - a^2); posterior
    // mean P0 / (P0 + r) y, variance P0 r / (P0 + r); lnL = log N(y; 0, P0 + r).
    Eigen::VectorXd a(1);
    a << 0.6;
    const double q = 1.5, r = 0.7, y = 1.3;
    double z = 0, sd = 0;
    const KalmanSums s = kalman_ar(a, q, r, &y, 1, &z, &sd, nullptr);
    const double P0 = q / (1 - 0.36);
    assert_true(std::abs(z - P0 / (P0 + r) * y) < 1e-14);
    assert_true(std::abs(sd - std::sqrt(P0 * r / (P0 + r))) < 1e-14);
    assert_true(std::abs(s.loglik - (-0.5 * (std::log(2 * M_PI * (P0 + r)) + y * y / (P0 + r)))) < 1e-14);
}

static void test_mackinnon_branches(void **)
{
    // Values of MacKinnon's (1994) surface: tau at the switch point -1.61 from
    // the small-p polynomial, beyond the table ends 0 and 1; monotone in tau.
    assert_true(mackinnon_p_constant(-20.0) == 0.0);
    assert_true(mackinnon_p_constant(3.0) == 1.0);
    double prev = 0.0;
    for (double tau = -18.0; tau < 2.7; tau += 0.1) {
        const double p = mackinnon_p_constant(tau);
        assert_true(p >= prev - 1e-12);
        prev = p;
    }
    // The 5 % critical value of the DF tau with constant is about -2.86
    // (MacKinnon 1994/2010); the surface must give p close to 0.05 there.
    assert_true(std::abs(mackinnon_p_constant(-2.8621) - 0.05) < 0.002);
}

static void test_ljung_box_white_noise_closed_form(void **)
{
    // Alternating series: rho_1 = -(m-1)/m, rho_2 = (m-2)/m exactly (mean 0).
    const std::size_t m = 100;
    std::vector<double> e(m);
    for (std::size_t t = 0; t < m; ++t)
        e[t] = t % 2 ? 1.0 : -1.0;
    const LjungBox lb = ljung_box(e.data(), m, 2, 0);
    const double r1 = -(m - 1.0) / m, r2 = (m - 2.0) / m;
    const double q = m * (m + 2.0) * (r1 * r1 / (m - 1.0) + r2 * r2 / (m - 2.0));
    assert_true(std::abs(lb.q - q) < 1e-9);
}

static void test_kalman_gradient_closed_form(void **)
{
    // AR(1), var_w = 1, one observation: f = P0 + lambda with P0 = 1 / (1 - a^2),
    // S = y^2 / f, L = ln f; dP0/da = 2a / (1 - a^2)^2.
    Eigen::VectorXd a(1);
    a << 0.6;
    const double lambda = 0.7, y = 1.3;
    const KalmanSumsGradient g = kalman_ar_gradient(a, lambda, &y, 1);
    const double P0 = 1.0 / (1 - 0.36), f = P0 + lambda, dP0 = 1.2 / ((1 - 0.36) * (1 - 0.36));
    assert_true(std::abs(g.sums.sum_e2_over_f - y * y / f) < 1e-14);
    assert_true(std::abs(g.sums.sum_log_f - std::log(f)) < 1e-14);
    assert_true(std::abs(g.d_e2_over_f[0] + y * y * dP0 / (f * f)) < 1e-13);
    assert_true(std::abs(g.d_e2_over_f[1] + y * y / (f * f)) < 1e-14);
    assert_true(std::abs(g.d_log_f[0] - dP0 / f) < 1e-13);
    assert_true(std::abs(g.d_log_f[1] - 1.0 / f) < 1e-14);
}

static void test_kalman_gradient_matches_differences(void **)
{
    // On AR(2) and AR(3) + noise records long enough to reach the steady gain,
    // the sums equal kalman_ar's and the derivatives equal central differences
    // of kalman_ar (truncation error about 1e-12 relative). 2e4 samples run
    // the steady stretch as one ARMA recursion, 3e5 as two halves in two
    // threads. The differences are taken of the filter run in state form (an
    // output requested keeps kalman_ar on the state recursion), and the
    // likelihood without outputs (the ARMA recursion) equals it.
    std::mt19937_64 gen(7);
    std::normal_distribution<double> normal(0.0, 1.0);
    const std::vector<std::vector<double>> models = {{1.2, -0.3}, {0.5, 0.2, -0.25}};
    for (const std::size_t length : {std::size_t{20000}, std::size_t{300000}})
        for (const auto &coef : models) {
            Eigen::VectorXd a =
                Eigen::Map<const Eigen::VectorXd>(coef.data(), static_cast<Eigen::Index>(coef.size()));
            const Eigen::Index p = a.size();
            const double lambda = 0.8;
            std::vector<double> y(length), z(coef.size(), 0.0), innovation(length);
            for (double &v : y) {
                double next = normal(gen);
                for (std::size_t i = 0; i < z.size(); ++i)
                    next += coef[i] * z[i];
                std::rotate(z.rbegin(), z.rbegin() + 1, z.rend());
                z[0] = next;
                v = next + std::sqrt(lambda) * normal(gen);
            }
            auto state_form = [&](const Eigen::VectorXd &coefs, double ratio) {
                return kalman_ar(coefs, 1.0, ratio, y.data(), y.size(), nullptr, nullptr, innovation.data());
            };
            const KalmanSumsGradient g = kalman_ar_gradient(a, lambda, y.data(), y.size());
            const KalmanSums s = state_form(a, lambda);
            const KalmanSums arma = kalman_ar(a, 1.0, lambda, y.data(), y.size(), nullptr, nullptr, nullptr);
            assert_true(std::abs(arma.sum_e2_over_f / s.sum_e2_over_f - 1.0) < 1e-12);
            assert_true(std::abs(arma.loglik / s.loglik - 1.0) < 1e-12);
            assert_true(std::abs(g.sums.sum_e2_over_f / s.sum_e2_over_f - 1.0) < 1e-12);
            assert_true(std::abs(g.sums.sum_log_f / s.sum_log_f - 1.0) < 1e-12);
            const double h = length > 100000 ? 1e-5 : 1e-6;
            for (Eigen::Index m = 0; m <= p; ++m) {
                Eigen::VectorXd ap = a, am = a;
                double lp = lambda, lm = lambda;
                if (m < p) {
                    ap[m] += h;
                    am[m] -= h;
                } else {
                    lp += h;
                    lm -= h;
                }
                const KalmanSums sp = state_form(ap, lp);
                const KalmanSums sm = state_form(am, lm);
                const double de2 = (sp.sum_e2_over_f - sm.sum_e2_over_f) / (2 * h);
                const double dlf = (sp.sum_log_f - sm.sum_log_f) / (2 * h);
                assert_true(std::abs(g.d_e2_over_f[m] - de2) <= 1e-6 * (std::abs(de2) + 1.0));
                assert_true(std::abs(g.d_log_f[m] - dlf) <= 1e-6 * (std::abs(dlf) + 1.0));
            }
        }
}

static void test_kernel_correlation_closed_forms(void **)
{
    using gyrf::core::AllanStat;
    using gyrf::core::kernel_correlation;
    // The autocorrelations of the overlapping second differences at lag u*m
    // (textbook forms, from the phase structure functions |l| and |l|^3):
    // white FM 1 - 3u/2 (u <= 1), u/2 - 1 (1..2); random-walk FM
    // 1 - 3u^2/2 + 3u^3/4 (u <= 1), (2 - u)^3 / 4 (1..2). Their correlation as
    // functions, by Simpson on a fine grid here: about 0.5896.
    auto wfm = [](double u) { return u <= 1 ? 1 - 1.5 * u : u / 2 - 1; };
    auto rwfm = [](double u) { return u <= 1 ? 1 - 1.5 * u * u + 0.75 * u * u * u : std::pow(2 - u, 3) / 4; };
    double ab = 0, aa = 0, bb = 0;
    const int n = 20000;
    for (int i = 0; i <= n; ++i) {
        const double u = 2.0 * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        ab += w * wfm(u) * rwfm(u);
        aa += w * wfm(u) * wfm(u);
        bb += w * rwfm(u) * rwfm(u);
    }
    const double expected = ab / std::sqrt(aa * bb);
    const std::size_t N = std::size_t{1} << 24;
    assert_true(std::abs(kernel_correlation(AllanStat::oadev, 0, -2, 4096, N) - expected) < 2e-3);
    assert_true(std::abs(kernel_correlation(AllanStat::oadev, -2, 0, 4096, N) - expected) < 2e-3);
    // White PM lives on the lattice u = 0, 1, 2 (autocorrelations 1, -2/3,
    // 1/6): against white FM (1, -1/2, 0 there; sum of squares 2m/3 over the
    // lags) kappa = (5/3) / sqrt((35/18)(2 m / 3)).
    for (std::size_t m : {256u, 4096u}) {
        const double md = static_cast<double>(m);
        const double wp = (5.0 / 3.0) / std::sqrt(35.0 / 18.0 * 2.0 * md / 3.0);
        assert_true(std::abs(kernel_correlation(AllanStat::oadev, 2, 0, m, N) / wp - 1.0) < 0.01);
    }
    // One type with itself: 1. The exact sum (m <= 33) and the integral
    // (beyond) meet.
    assert_true(kernel_correlation(AllanStat::mdev, -1, -1, 100, N) == 1.0);
    const double small = kernel_correlation(AllanStat::oadev, 0, -1, 32, N);
    const double large = kernel_correlation(AllanStat::oadev, 0, -1, 64, N);
    assert_true(small > 0.9 && std::abs(small - large) < 2e-3);
}

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fast_exp_matches_libm),
        cmocka_unit_test(test_hampel_matches_brute_force),
        cmocka_unit_test(test_autocovariance_closed_forms),
        cmocka_unit_test(test_reflection_round_trip),
        cmocka_unit_test(test_kalman_scalar_closed_form),
        cmocka_unit_test(test_kalman_gradient_closed_form),
        cmocka_unit_test(test_kalman_gradient_matches_differences),
        cmocka_unit_test(test_mackinnon_branches),
        cmocka_unit_test(test_ljung_box_white_noise_closed_form),
        cmocka_unit_test(test_kernel_correlation_closed_forms),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
