// Unit tests of the particle-filter building blocks against closed forms:
// offspring counts of each resampler on fixed weights (mean N w_i and the
// scheme's known variance), the Epanechnikov kernel's covariance I/(n+4), and
// the optimal bandwidth constant.
#include "filter/drift_filters.hpp"
#include "filter/resample.hpp"
#include "filter/rng.hpp"

#include <cmath>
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

struct Moments {
    std::vector<double> mean, var;
};

Moments offspring(Resampler scheme, const std::vector<double> &w, int reps)
{
    const std::size_t n = w.size();
    Rng rng(99);
    std::vector<std::size_t> anc(n);
    std::vector<double> scratch(n), s1(n, 0.0), s2(n, 0.0);
    std::vector<double> count(n);
    for (int r = 0; r < reps; ++r) {
        std::fill(count.begin(), count.end(), 0.0);
        resample(scheme, w.data(), n, rng, anc.data(), scratch.data());
        for (std::size_t j = 0; j < n; ++j) {
            assert_true(anc[j] < n);
            count[anc[j]] += 1.0;
        }
        for (std::size_t i = 0; i < n; ++i) {
            s1[i] += count[i];
            s2[i] += count[i] * count[i];
        }
    }
    Moments m;
    for (std::size_t i = 0; i < n; ++i) {
        const double mu = s1[i] / reps;
        m.mean.push_back(mu);
        m.var.push_back(s2[i] / reps - mu * mu);
    }
    return m;
}

} // namespace

static void test_resampler_offspring(void **)
{
    const std::vector<double> w = {0.05, 0.30, 0.0, 0.125, 0.2, 0.325}; // N = 6, sums to 1
    const double N = static_cast<double>(w.size());
    const int reps = 200000;
    for (int s = 0; s < 4; ++s) {
        const auto scheme = static_cast<Resampler>(s);
        const Moments m = offspring(scheme, w, reps);
        for (std::size_t i = 0; i < w.size(); ++i) {
            const double nw = N * w[i], frac = nw - std::floor(nw);
            // Unbiased: E[count] = N w_i, to 5 standard errors of the mean.
            const double se = std::sqrt(std::max(nw * (1.0 - w[i]), 1e-12) / reps);
            assert_true(std::abs(m.mean[i] - nw) <= 5.0 * se + 1e-12);
            double expect_var = 0.0;
            switch (scheme) {
            case Resampler::multinomial: expect_var = N * w[i] * (1.0 - w[i]); break; // binomial
            case Resampler::systematic:                                               // floor or ceil
            case Resampler::stratified: expect_var = -1.0; break;                      // bounds below
            case Resampler::residual: {
                double R = 0.0;
                for (double v : w)
                    R += N * v - std::floor(N * v);
                const double r = frac / R;
                expect_var = R * r * (1.0 - r); // binomial on the residual draws
                break;
            }
            }
            if (expect_var >= 0.0) {
                assert_true(std::abs(m.var[i] - expect_var) <= 0.03 * expect_var + 1e-3);
            } else if (scheme == Resampler::systematic) {
                // Count is floor(N w) or ceil(N w): variance frac (1 - frac) exactly.
                assert_true(std::abs(m.var[i] - frac * (1.0 - frac)) <= 0.03 * frac * (1.0 - frac) + 1e-3);
            } else {
                // Stratified: between systematic's and multinomial's.
                assert_true(m.var[i] <= N * w[i] * (1.0 - w[i]) + 1e-3);
                assert_true(m.var[i] >= frac * (1.0 - frac) - 1e-3);
            }
        }
        // A zero weight never has offspring.
        assert_true(m.mean[2] == 0.0);
    }
}

static void test_epanechnikov_covariance(void **)
{
    Rng rng(5);
    for (int n : {1, 2, 4}) {
        const int draws = 400000;
        std::vector<double> x(static_cast<std::size_t>(n)), g(static_cast<std::size_t>(n) + 2);
        Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
        double max_norm = 0.0;
        for (int d = 0; d < draws; ++d) {
            epanechnikov_draw(rng, n, x.data(), g.data());
            const Eigen::Map<const Eigen::VectorXd> v(x.data(), n);
            C += v * v.transpose();
            max_norm = std::max(max_norm, v.norm());
        }
        C /= draws;
        // Support is the unit ball; covariance I / (n + 4) (Epanechnikov kernel).
        assert_true(max_norm <= 1.0);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double want = i == j ? 1.0 / (n + 4) : 0.0;
                assert_true(std::abs(C(i, j) - want) < 0.01 / (n + 4) + 5.0 / std::sqrt(draws) / (n + 4));
            }
    }
}

static void test_jitter_covariance_is_h2_S_over_n_plus_4(void **)
{
    // x + h D eps with D D^T = S: covariance h^2 S / (n + 4), measured over draws.
    Rng rng(17);
    const int n = 2;
    Eigen::Matrix2d S;
    S << 2.0, 0.6, 0.6, 0.5;
    const Eigen::Matrix2d D = S.llt().matrixL();
    const double h = epanechnikov_bandwidth(n, 200);
    const int draws = 400000;
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    double x[2], g[4];
    for (int d = 0; d < draws; ++d) {
        epanechnikov_draw(rng, n, x, g);
        const Eigen::Vector2d j = h * D * Eigen::Vector2d(x[0], x[1]);
        C += j * j.transpose();
    }
    C /= draws;
    const Eigen::Matrix2d want = h * h * S / (n + 4);
    assert_true((C - want).cwiseAbs().maxCoeff() < 0.02 * want.cwiseAbs().maxCoeff());
}

static void test_normal_generator(void **)
{
    // Ziggurat normals: moments and tail probabilities of N(0, 1) over 2e6 draws
    // (tolerances 5 standard errors).
    Rng rng(2024);
    const int n = 2000000;
    double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
    int beyond2 = 0, beyond3 = 0, beyond_r = 0;
    for (int i = 0; i < n; ++i) {
        const double z = rng.normal();
        s1 += z;
        s2 += z * z;
        s3 += z * z * z;
        s4 += z * z * z * z;
        beyond2 += std::abs(z) > 2.0;
        beyond3 += std::abs(z) > 3.0;
        beyond_r += std::abs(z) > 3.442619855899;
    }
    const double dn = n;
    assert_true(std::abs(s1 / dn) < 5.0 / std::sqrt(dn));
    assert_true(std::abs(s2 / dn - 1.0) < 5.0 * std::sqrt(2.0 / dn));
    assert_true(std::abs(s3 / dn) < 5.0 * std::sqrt(15.0 / dn));
    assert_true(std::abs(s4 / dn - 3.0) < 5.0 * std::sqrt(96.0 / dn));
    auto check_tail = [&](int count, double p) { // P(|Z| > t), binomial tolerance
        assert_true(std::abs(count / dn - p) < 5.0 * std::sqrt(p * (1 - p) / dn));
    };
    check_tail(beyond2, 0.04550026389635842);
    check_tail(beyond3, 0.002699796063260207);
    check_tail(beyond_r, 5.761e-4); // the ziggurat's tail branch: 2 (1 - Phi(3.4426))
}

static void test_bandwidth_constant(void **)
{
    // n = 1: A = (8 * 5 * 2 sqrt(pi) / 2)^(1/5) = 2.3449, the Epanechnikov
    // constant of Silverman (1986, Table 3.1: 2.34).
    assert_true(std::abs(epanechnikov_bandwidth(1, 1) - 2.3449) < 1e-4);
    // Scaling with N^(-1/(n+4)).
    assert_true(std::abs(epanechnikov_bandwidth(2, 64) / epanechnikov_bandwidth(2, 1) - std::pow(64.0, -1.0 / 6)) < 1e-12);
}

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resampler_offspring),
        cmocka_unit_test(test_epanechnikov_covariance),
        cmocka_unit_test(test_jitter_covariance_is_h2_S_over_n_plus_4),
        cmocka_unit_test(test_bandwidth_constant),
        cmocka_unit_test(test_normal_generator),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
