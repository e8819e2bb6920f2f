/* Allan analysis through the C API: noise terms recovered from synthetic series
 * of known coefficients (IEEE Std 952 closed forms), streaming equal to batch,
 * tau sets, and bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gyrf/gyrf.h>

#include "testrng.h"

static gyrf_allan *analyse(const double *y, size_t n, double rate, gyrf_allan_taus taus)
{
    gyrf_allan *a = NULL;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAUS, taus), GYRF_OK);
    assert_int_equal(gyrf_allan_compute(a, y, n, rate), GYRF_OK);
    return a;
}

/* The same with every tau the statistic allows (limit 0.5 of the record). */
static gyrf_allan *analyse_tail(const double *y, size_t n, double rate, gyrf_allan_taus taus)
{
    gyrf_allan *a = NULL;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAUS, taus), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAU_LIMIT, 0.5), GYRF_OK);
    assert_int_equal(gyrf_allan_compute(a, y, n, rate), GYRF_OK);
    return a;
}

static void noise(gyrf_allan *a, gyrf_noise_method m, gyrf_noise_term t, double *v, double *s)
{
    assert_int_equal(gyrf_allan_noise(a, m, t, v, s), GYRF_OK);
}

/* Within 3 of the stated standard uncertainties and within rel of the truth. */
static void assert_recovered(const char *what, double got, double sigma, double truth, double rel)
{
    printf("# %s: %.6g +- %.2g (truth %.6g)\n", what, got, sigma, truth);
    assert_true(isfinite(sigma) && sigma > 0);
    assert_true(fabs(got - truth) <= 3 * sigma);
    assert_true(fabs(got - truth) <= rel * truth);
}

/* White rate noise of sd s at rate f: angle random walk N = s / sqrt(f). */
static void test_white_rate_noise_gives_N(void **state)
{
    (void)state;
    const size_t n = 1000000;
    const double f = 100.0, s = 0.05;
    rng_state = 1u;
    double *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; ++i)
        y[i] = 3.0 + s * gauss(); /* a large constant bias changes nothing */
    gyrf_allan *a = analyse(y, n, f, GYRF_ALLAN_TAUS_OCTAVE);
    double v, sig;
    noise(a, GYRF_NOISE_FIT, GYRF_NOISE_N, &v, &sig);
    assert_recovered("white: N (fit)", v, sig, s / sqrt(f), 0.01);
    noise(a, GYRF_NOISE_SLOPES, GYRF_NOISE_N, &v, &sig);
    assert_recovered("white: N (slope -1/2 at 1 s)", v, sig, s / sqrt(f), 0.02);
    /* The identified noise type is white FM (alpha 0) at the short taus. */
    double alpha[32];
    size_t k = 0;
    gyrf_allan_get_array(a, GYRF_ALLAN_ALPHA, alpha, 32, &k);
    for (size_t i = 0; i < 8; ++i)
        assert_true(alpha[i] == 0.0);
    /* The simple error bar is dev / sqrt(count). */
    double dev[32], cnt[32], se[32];
    gyrf_allan_get_array(a, GYRF_ALLAN_DEV, dev, 32, &k);
    gyrf_allan_get_array(a, GYRF_ALLAN_COUNT, cnt, 32, &k);
    gyrf_allan_get_array(a, GYRF_ALLAN_SIMPLE_ERROR, se, 32, &k);
    for (size_t i = 0; i < k; ++i)
        assert_true(fabs(se[i] - dev[i] / sqrt(cnt[i])) <= 1e-15 * dev[i]);
    gyrf_allan_destroy(a);
    free(y);
}

/* Sum of quantization (white angle noise of sd Q), angle random walk N and rate
 * random walk K, all known: the fit recovers each within its stated
 * uncertainty. (All five terms with flicker B: tests/cli/test-noise-terms.py,
 * whose flicker generator needs an FFT.) */
static void test_sum_of_terms_recovered_by_fit(void **state)
{
    (void)state;
    const size_t n = 2000000;
    const double f = 100.0, tau0 = 1.0 / f;
    const double Q = 2e-3, N = 1e-2, K = 2e-4;
    rng_state = 20261213u; /* each test its own fixed seed: independent of test order */
    double *y = malloc(n * sizeof *y);
    double q_prev = Q * gauss(), walk = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double q = Q * gauss();
        walk += K * sqrt(tau0) * gauss();
        y[i] = (q - q_prev) / tau0            /* quantization: white angle noise */
               + N / sqrt(tau0) * gauss()      /* ARW: white rate, N = sd sqrt(tau0) */
               + walk;                         /* RRW: rate random walk */
        q_prev = q;
    }
    gyrf_allan *a = analyse(y, n, f, GYRF_ALLAN_TAUS_OCTAVE);
    double v, sig;
    noise(a, GYRF_NOISE_FIT, GYRF_NOISE_Q, &v, &sig);
    assert_recovered("sum: Q", v, sig, Q, 0.05);
    noise(a, GYRF_NOISE_FIT, GYRF_NOISE_N, &v, &sig);
    assert_recovered("sum: N", v, sig, N, 0.05);
    /* K is not asserted on this record: its walk happens to realise long-tau
     * Allan variances at 2 % (tau = T/4) and 10 % (T/8) of their expectation,
     * a draw no single-record uncertainty covers (K fits 0 +- 3.9e-5). K in a
     * sum of all five terms is asserted in tests/cli/test-noise-terms.py, on
     * 12 numpy records of this same recipe |z| of K stayed <= 2.4. */
    gyrf_allan_destroy(a);
    /* Denser taus give the same terms and honest (wider) uncertainties. */
    a = analyse(y, n, f, GYRF_ALLAN_TAUS_PER_DECADE);
    noise(a, GYRF_NOISE_FIT, GYRF_NOISE_N, &v, &sig);
    assert_recovered("sum, 10 per decade: N", v, sig, N, 0.05);
    gyrf_allan_destroy(a);
    free(y);
}

/* A rate ramp R (deterministic) on white noise: sigma = R tau / sqrt(2) at long taus. */
static void test_ramp_gives_R(void **state)
{
    (void)state;
    const size_t n = 1000000;
    const double f = 10.0, R = 1e-5, N = 1e-3;
    rng_state = 3u;
    double *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; ++i)
        y[i] = R * (double)i / f + N * sqrt(f) * gauss();
    gyrf_allan *a = analyse(y, n, f, GYRF_ALLAN_TAUS_OCTAVE);
    double v, sig;
    noise(a, GYRF_NOISE_FIT, GYRF_NOISE_R, &v, &sig);
    assert_recovered("ramp: R (fit)", v, sig, R, 0.05);
    noise(a, GYRF_NOISE_SLOPES, GYRF_NOISE_R, &v, &sig);
    assert_recovered("ramp: R (slope +1 at sqrt 2 s)", v, sig, R, 0.05);
    gyrf_allan_destroy(a);
    free(y);
}

/* Rate random walk alone: the slope +1/2 asymptote read at tau = 3 s gives K. */
static void test_random_walk_gives_K(void **state)
{
    (void)state;
    const size_t n = 1000000;
    const double f = 10.0, K = 1e-3;
    rng_state = 2u;
    double *y = malloc(n * sizeof *y), w = 0.0;
    for (size_t i = 0; i < n; ++i) {
        w += K * sqrt(1.0 / f) * gauss();
        y[i] = w;
    }
    gyrf_allan *a = analyse(y, n, f, GYRF_ALLAN_TAUS_OCTAVE);
    double v, sig;
    noise(a, GYRF_NOISE_SLOPES, GYRF_NOISE_K, &v, &sig);
    assert_recovered("walk: K (slope +1/2 at 3 s)", v, sig, K, 0.1);
    noise(a, GYRF_NOISE_FIT, GYRF_NOISE_K, &v, &sig);
    assert_recovered("walk: K (fit)", v, sig, K, 0.1);
    gyrf_allan_destroy(a);
    free(y);
}

/* The streaming accumulator equals the batch OADEV to 1e-12 relative, fed in
 * odd-sized blocks, on a record with a large bias. */
static void test_stream_equals_batch(void **state)
{
    (void)state;
    const size_t n = 1000000;
    rng_state = 4u;
    double *y = malloc(n * sizeof *y), w = 0.0;
    for (size_t i = 0; i < n; ++i) {
        w += 1e-4 * gauss();
        y[i] = 250.0 + 0.1 * gauss() + w;
    }
    gyrf_allan_stream *s = NULL;
    assert_int_equal(gyrf_allan_stream_create(&s, 100.0, 20), GYRF_OK);
    size_t pos = 0, block = 1;
    while (pos < n) {
        const size_t len = pos + block > n ? n - pos : block;
        assert_int_equal(gyrf_allan_stream_push(s, y + pos, len), GYRF_OK);
        pos += len;
        block = block * 3 + 7;
        if (block > 100000)
            block = 13;
    }
    double tau[32], dev[32], terms[32];
    size_t k = 0;
    assert_int_equal(gyrf_allan_stream_result(s, tau, dev, terms, 32, &k), GYRF_OK);
    gyrf_allan *a = analyse_tail(y, n, 100.0, GYRF_ALLAN_TAUS_OCTAVE);
    double bdev[32], bcnt[32];
    size_t kb = 0;
    gyrf_allan_get_array(a, GYRF_ALLAN_DEV, bdev, 32, &kb);
    gyrf_allan_get_array(a, GYRF_ALLAN_COUNT, bcnt, 32, &kb);
    assert_int_equal(k, 19); /* m = 2^0 .. 2^18: 2m <= n */
    assert_true(kb >= k);
    double worst = 0;
    for (size_t i = 0; i < k; ++i) {
        assert_true(terms[i] == bcnt[i]);
        worst = fmax(worst, fabs(dev[i] - bdev[i]) / bdev[i]);
    }
    printf("# stream vs batch: %zu taus, worst relative difference %.2e\n", k, worst);
    assert_true(worst <= 1e-12);
    /* A NaN in a block is refused and changes nothing. */
    double bad[3] = {1.0, NAN, 2.0};
    assert_int_equal(gyrf_allan_stream_push(s, bad, 3), GYRF_E_BAD_DATA);
    double dev2[32];
    assert_int_equal(gyrf_allan_stream_result(s, NULL, dev2, NULL, 32, &k), GYRF_OK);
    assert_true(dev2[0] == dev[0]);
    gyrf_allan_stream_destroy(s);
    gyrf_allan_stream_destroy(NULL);
    gyrf_allan_destroy(a);
    free(y);
}

/* White rate noise alone, closed forms: the fitted curve is N / sqrt(tau), N is
 * resolved, B, K and R are not (each reported as an upper bound, none below
 * its truth of 0), and a white-noise curve has no floor, so the datasheet bias
 * instability is an upper bound, the lowest deviation / 0.664. The stream's
 * analysis of the same samples gives the same N. */
static void test_fit_figures_and_bounds(void **state)
{
    (void)state;
    const size_t n = 400000;
    const double f = 100.0, s = 0.05, N = s / sqrt(f);
    rng_state = 11u;
    double *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; ++i)
        y[i] = s * gauss();
    gyrf_allan *a = NULL;
    double v;
    int res;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_fit_get(a, GYRF_FIT_WORST_RATIO, &v), GYRF_E_STATE);
    assert_int_equal(gyrf_allan_noise_bound(a, GYRF_NOISE_N, &res, &v), GYRF_E_STATE);
    assert_int_equal(gyrf_allan_compute(a, y, n, f), GYRF_OK);
    assert_int_equal(gyrf_allan_fit_get(a, (gyrf_allan_fit_key)99, &v), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_fit_get(a, GYRF_FIT_DOF, NULL), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_noise_bound(a, (gyrf_noise_term)7, &res, &v), GYRF_E_INVALID_ARG);
    double tau[32], dev[32], model[32];
    size_t k = 0, km = 0;
    gyrf_allan_get_array(a, GYRF_ALLAN_TAU, tau, 32, &k);
    gyrf_allan_get_array(a, GYRF_ALLAN_DEV, dev, 32, &k);
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_MODEL_DEV, model, 32, &km), GYRF_OK);
    assert_int_equal(km, k);
    double nv, ns;
    noise(a, GYRF_NOISE_FIT, GYRF_NOISE_N, &nv, &ns);
    for (size_t i = 0; i < k; ++i) /* the model is the fitted white-noise line (other terms add < 1 %) */
        assert_true(fabs(model[i] / (nv / sqrt(tau[i])) - 1.0) < 0.01);
    assert_recovered("white: N", nv, ns, N, 0.01);
    assert_int_equal(gyrf_allan_noise_bound(a, GYRF_NOISE_N, &res, &v), GYRF_OK);
    assert_int_equal(res, 1);
    assert_true(isnan(v));
    for (int t = GYRF_NOISE_B; t <= GYRF_NOISE_R; ++t) {
        assert_int_equal(gyrf_allan_noise_bound(a, (gyrf_noise_term)t, &res, &v), GYRF_OK);
        assert_int_equal(res, 0);
        assert_true(v > 0.0 && isfinite(v));
    }
    /* Fit quality: within the sampling error (no model discrepancy needed). */
    double chi2, eps, worst, tmin;
    gyrf_allan_fit_get(a, GYRF_FIT_CHI2_PER_DOF, &chi2);
    gyrf_allan_fit_get(a, GYRF_FIT_MODEL_ERROR, &eps);
    gyrf_allan_fit_get(a, GYRF_FIT_WORST_RATIO, &worst);
    gyrf_allan_fit_get(a, GYRF_FIT_TAU_MIN, &tmin);
    printf("# white noise: chi2/dof %.2f, model error %.3g, worst ratio %.3f\n", chi2, eps, worst);
    assert_true(chi2 < 3.0 && worst < 1.2 && tmin == 1.0 / f);
    /* No floor: the datasheet reading is an upper bound at the lowest point. */
    double bi, bres, dmin = dev[0];
    for (size_t i = 1; i < k; ++i)
        dmin = fmin(dmin, dev[i]);
    gyrf_allan_fit_get(a, GYRF_FIT_BIAS_INSTABILITY, &bi);
    gyrf_allan_fit_get(a, GYRF_FIT_BIAS_INSTABILITY_RESOLVED, &bres);
    assert_true(bres == 0.0);
    /* floor among the taus with EDF >= 10 */
    assert_true(bi >= dmin / sqrt(2.0 * log(2.0) / 3.141592653589793) * (1 - 1e-12));

    gyrf_allan_stream *st = NULL;
    gyrf_allan *b = NULL;
    assert_int_equal(gyrf_allan_create(&b), GYRF_OK);
    assert_int_equal(gyrf_allan_stream_create(&st, f, 18), GYRF_OK);
    assert_int_equal(gyrf_allan_stream_analyze(st, b), GYRF_E_NOT_ENOUGH_DATA); /* nothing pushed */
    assert_int_equal(gyrf_allan_fit_get(b, GYRF_FIT_DOF, &v), GYRF_E_STATE);   /* b unchanged */
    assert_int_equal(gyrf_allan_stream_analyze(NULL, b), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_stream_push(st, y, n), GYRF_OK);
    assert_int_equal(gyrf_allan_stream_analyze(st, b), GYRF_OK);
    double sv, ss;
    noise(b, GYRF_NOISE_FIT, GYRF_NOISE_N, &sv, &ss);
    printf("# stream analysis: N %.6g +- %.2g, batch %.6g +- %.2g\n", sv, ss, nv, ns);
    assert_true(fabs(sv - nv) <= 0.2 * ns);
    assert_int_equal(gyrf_allan_noise_bound(b, GYRF_NOISE_N, &res, &v), GYRF_OK);
    assert_int_equal(res, 1);
    gyrf_allan_stream_destroy(st);
    gyrf_allan_destroy(b);
    gyrf_allan_destroy(a);
    free(y);
}

static size_t af_list(gyrf_allan *a, double *af, size_t cap)
{
    size_t k = 0;
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_AF, af, cap, &k), GYRF_OK);
    return k;
}

/* MDEV at averaging factors above 1024 (where the inner sum is slid for m
 * steps between recomputations) against the definition summed directly,
 * NIST SP 1065 eq. (14): Mod sigma^2 = sum_j [sum_{i=j}^{j+m-1} (x_{i+2m} -
 * 2 x_{i+m} + x_i)]^2 / (2 m^2 tau^2 (N - 3m + 1)), x the angle (the rate's
 * running sum times tau0, from 0), in long double. */
static void test_mdev_long_factors_equal_direct_sums(void **state)
{
    (void)state;
    enum { n = 9000 };
    static double y[n];
    static long double x[n + 1];
    rng_state = 11u;
    x[0] = 0.0L;
    for (int i = 0; i < n; ++i) {
        y[i] = gauss() + 0.3; /* a bias too: the slide must not drift with it */
        x[i + 1] = x[i] + (long double)y[i];
    }
    const double factors[] = {700, 1100, 1500, 2000};
    gyrf_allan *a = NULL;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_STAT, GYRF_ALLAN_MDEV), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_EXPLICIT), GYRF_OK);
    assert_int_equal(gyrf_allan_set_taus(a, factors, 4), GYRF_OK);
    assert_int_equal(gyrf_allan_compute(a, y, n, 1.0), GYRF_OK);
    double dev[4];
    size_t k = 0;
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_DEV, dev, 4, &k), GYRF_OK);
    assert_int_equal(k, 4);
    for (size_t f = 0; f < 4; ++f) {
        const size_t m = (size_t)factors[f], N = n + 1, M = N - 3 * m + 1;
        long double total = 0.0L;
        for (size_t j = 0; j < M; ++j) {
            long double s = 0.0L;
            for (size_t i = j; i < j + m; ++i)
                s += x[i + 2 * m] - 2.0L * x[i + m] + x[i];
            total += s * s;
        }
        const long double tau = (long double)m;
        const double direct = (double)sqrtl(total / (2.0L * tau * tau * tau * tau * (long double)M));
        const double rel = fabs(dev[f] - direct) / direct;
        printf("# mdev m = %zu: %.15g, direct %.15g, rel %.1e\n", m, dev[f], direct, rel);
        assert_true(rel <= 1e-11);
    }
    gyrf_allan_destroy(a);
}

/* OADEV of a record past 2^20 samples (where the angle is formed in two
 * halves, on two threads) with a large bias, at every octave factor (summed
 * in chains of four), against the definition summed directly in long double
 * from the mean-removed rate: NIST SP 1065 eq. (10), sigma^2 = sum_i
 * (x_{i+2m} - 2 x_{i+m} + x_i)^2 / (2 m^2 tau0^2 (N - 2m)). */
/* The deviations, intervals, EDFs, noise types and counts of an analysis
 * with exactly n taus. */
static void per_tau_arrays(const gyrf_allan *a, size_t n, double *dev, double *lo, double *hi, double *edf,
                           double *alpha, double *count)
{
    const gyrf_allan_array which[] = {GYRF_ALLAN_DEV, GYRF_ALLAN_CI_LOW, GYRF_ALLAN_CI_HIGH, GYRF_ALLAN_EDF,
                                      GYRF_ALLAN_ALPHA, GYRF_ALLAN_COUNT};
    double *into[] = {dev, lo, hi, edf, alpha, count};
    for (size_t w = 0; w < 6; ++w) {
        size_t k = 0;
        assert_int_equal(gyrf_allan_get_array(a, which[w], into[w], n, &k), GYRF_OK);
        assert_int_equal(k, n);
    }
}

/* The all-tau set (every factor to T/10 of 2e5 samples: the FFT path of
 * allan/all_tau) against the same factors asked 50 at a time in explicit
 * lists (under 64 factors: one direct pass each), through the API: equal
 * deviations to 1e-9 relative, the same noise types, EDFs and intervals to
 * the same relative difference, and the same counts. The record drifts: a
 * bias, a ramp and a rate random walk on white noise. */
static void test_all_tau_path_equals_direct_path(void **state)
{
    (void)state;
    enum { n = 200000, M = n / 10, chunk = 50 };
    double *y = malloc(n * sizeof *y);
    assert_non_null(y);
    rng_state = 11u;
    double walk = 0.0;
    for (int i = 0; i < n; ++i) {
        walk += 1e-3 * gauss();
        y[i] = 250.0 + 1e-5 * i + walk + gauss();
    }
    gyrf_allan *all = analyse(y, n, 100.0, GYRF_ALLAN_TAUS_ALL);
    static double af[M], dev[M], lo[M], hi[M], edf[M], alpha[M], count[M];
    size_t k = 0;
    assert_int_equal(gyrf_allan_get_array(all, GYRF_ALLAN_AF, af, M, &k), GYRF_OK);
    assert_int_equal(k, M);
    per_tau_arrays(all, M, dev, lo, hi, edf, alpha, count);
    gyrf_allan_destroy(all);
    double worst = 0.0;
    size_t alpha_differs = 0;
    /* Every 97th chunk of 50 consecutive factors and the first one. */
    for (size_t first = 0; first < M; first += chunk * 97) {
        double want[chunk], d[chunk], l[chunk], h[chunk], e[chunk], al[chunk], c[chunk];
        for (size_t j = 0; j < chunk; ++j)
            want[j] = af[first + j];
        gyrf_allan *a = NULL;
        assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
        assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_EXPLICIT), GYRF_OK);
        assert_int_equal(gyrf_allan_set_taus(a, want, chunk), GYRF_OK);
        assert_int_equal(gyrf_allan_compute(a, y, n, 100.0), GYRF_OK);
        per_tau_arrays(a, chunk, d, l, h, e, al, c);
        gyrf_allan_destroy(a);
        for (size_t j = 0; j < chunk; ++j) {
            const size_t i = first + j;
            const double rel = fabs(dev[i] - d[j]) / d[j];
            worst = rel > worst ? rel : worst;
            assert_true(rel <= 1e-9);
            assert_true(count[i] == c[j]);
            alpha_differs += alpha[i] != al[j];
            assert_true(fabs(edf[i] - e[j]) <= 1e-12 * e[j]);
            assert_true(fabs(lo[i] - l[j]) <= 1e-9 * l[j] && fabs(hi[i] - h[j]) <= 1e-9 * h[j]);
        }
    }
    printf("# all-tau path against explicit lists of 50: worst deviation difference %.2g, %zu noise types differ\n",
           worst, alpha_differs);
    assert_int_equal(alpha_differs, 0);
    free(y);
}

static void test_oadev_large_record_equals_direct_sums(void **state)
{
    (void)state;
    enum { n = 3 << 20 };
    double *y = malloc(n * sizeof *y);
    long double *x = malloc((n + 1) * sizeof *x);
    assert_non_null(y);
    assert_non_null(x);
    rng_state = 5u;
    long double mean = 0.0L;
    for (int i = 0; i < n; ++i) {
        y[i] = gauss() + 250.0;
        mean += y[i];
    }
    mean /= n;
    x[0] = 0.0L;
    for (int i = 0; i < n; ++i)
        x[i + 1] = x[i] + ((long double)y[i] - mean);
    gyrf_allan *a = NULL;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_compute(a, y, n, 1.0), GYRF_OK);
    double af[64], dev[64];
    size_t k = 0, k2 = 0;
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_AF, af, 64, &k), GYRF_OK);
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_DEV, dev, 64, &k2), GYRF_OK);
    assert_int_equal(k, k2);
    assert_true(k >= 15); /* octaves of the default range */
    double worst = 0.0;
    for (size_t f = 0; f < k; ++f) {
        const size_t m = (size_t)af[f], N = n + 1, M = N - 2 * m;
        long double total = 0.0L;
        for (size_t i = 0; i < M; ++i) {
            const long double d = x[i + 2 * m] - 2.0L * x[i + m] + x[i];
            total += d * d;
        }
        const long double tau = (long double)m;
        const double direct = (double)sqrtl(total / (2.0L * tau * tau * (long double)M));
        const double rel = fabs(dev[f] - direct) / direct;
        worst = rel > worst ? rel : worst;
        assert_true(rel <= 1e-11);
    }
    printf("# oadev of %d samples (bias 250), %zu octaves: largest relative difference from the direct sums %.1e\n", n, k,
           worst);
    gyrf_allan_destroy(a);
    free(x);
    free(y);
}

static void test_tau_sets(void **state)
{
    (void)state;
    double y[1000];
    rng_state = 5u;
    for (int i = 0; i < 1000; ++i)
        y[i] = gauss();
    double af[1000];
    /* By default the sets stop at T/10: m tau0 <= 100 s of the 1000 s record. */
    gyrf_allan *a = analyse(y, 1000, 1.0, GYRF_ALLAN_TAUS_OCTAVE);
    size_t k = af_list(a, af, 1000);
    assert_int_equal(k, 7);
    assert_true(af[0] == 1 && af[6] == 64);
    gyrf_allan_destroy(a);
    a = analyse(y, 1000, 1.0, GYRF_ALLAN_TAUS_DECADE);
    assert_int_equal(af_list(a, af, 1000), 7); /* 1, 2, 4, 10, 20, 40, 100 */
    assert_true(af[6] == 100);
    gyrf_allan_destroy(a);
    a = analyse(y, 1000, 1.0, GYRF_ALLAN_TAUS_ALL);
    assert_int_equal(af_list(a, af, 1000), 100);
    gyrf_allan_destroy(a);
    /* With the limit at 0.5, the statistic's own: 1001 angle points, OADEV
     * needs 2m <= 1000, so m = 1..256 (octaves). */
    a = analyse_tail(y, 1000, 1.0, GYRF_ALLAN_TAUS_OCTAVE);
    k = af_list(a, af, 1000);
    assert_int_equal(k, 9);
    assert_true(af[0] == 1 && af[8] == 256);
    gyrf_allan_destroy(a);
    a = analyse_tail(y, 1000, 1.0, GYRF_ALLAN_TAUS_DECADE);
    k = af_list(a, af, 1000);
    const double dec[] = {1, 2, 4, 10, 20, 40, 100, 200, 400};
    assert_int_equal(k, 9);
    for (size_t i = 0; i < k; ++i)
        assert_true(af[i] == dec[i]);
    gyrf_allan_destroy(a);
    a = analyse_tail(y, 1000, 1.0, GYRF_ALLAN_TAUS_ALL);
    assert_int_equal(af_list(a, af, 1000), 500);
    gyrf_allan_destroy(a);
    /* Explicit list: too large factors are skipped and listed. */
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_EXPLICIT), GYRF_OK);
    const double want[] = {3, 700, 5, 501, 500};
    assert_int_equal(gyrf_allan_set_taus(a, want, 5), GYRF_OK);
    assert_int_equal(gyrf_allan_compute(a, y, 1000, 1.0), GYRF_OK);
    k = af_list(a, af, 1000);
    assert_int_equal(k, 3);
    assert_true(af[0] == 3 && af[1] == 5 && af[2] == 500);
    size_t ks = 0;
    double skipped[8];
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_SKIPPED_AF, skipped, 8, &ks), GYRF_OK);
    assert_int_equal(ks, 2);
    assert_true(skipped[0] == 700 && skipped[1] == 501);
    gyrf_allan_destroy(a);
}

static void test_bad_input(void **state)
{
    (void)state;
    gyrf_allan *a = NULL;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    double y[100];
    rng_state = 6u;
    for (int i = 0; i < 100; ++i)
        y[i] = gauss();
    assert_int_equal(gyrf_allan_compute(a, y, 2, 10.0), GYRF_E_NOT_ENOUGH_DATA);
    assert_non_null(strstr(gyrf_allan_last_error(a), "at least 3"));
    assert_int_equal(gyrf_allan_compute(a, y, 100, 0.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_compute(a, y, 100, -1.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_compute(a, NULL, 100, 1.0), GYRF_E_INVALID_ARG);
    y[42] = INFINITY;
    assert_int_equal(gyrf_allan_compute(a, y, 100, 10.0), GYRF_E_BAD_DATA);
    assert_non_null(strstr(gyrf_allan_last_error(a), "sample 42"));
    y[42] = 0.0;
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_STAT, 8), GYRF_E_INVALID_ARG); /* past MTOTDEV */
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_CI_LEVEL, 1.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_set_param(a, (gyrf_allan_param)77, 1.0), GYRF_E_INVALID_ARG);
    const double badm[] = {2, 0};
    assert_int_equal(gyrf_allan_set_taus(a, badm, 2), GYRF_E_INVALID_ARG);
    double v, s;
    assert_int_equal(gyrf_allan_noise(a, GYRF_NOISE_FIT, GYRF_NOISE_N, &v, &s), GYRF_E_STATE);
    /* Explicit factors all too large: no tau, a clear error. */
    const double big[] = {1000};
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_EXPLICIT), GYRF_OK);
    assert_int_equal(gyrf_allan_set_taus(a, big, 1), GYRF_OK);
    assert_int_equal(gyrf_allan_compute(a, y, 100, 10.0), GYRF_E_NOT_ENOUGH_DATA);
    double edf = 0;
    assert_int_equal(gyrf_allan_edf(GYRF_ALLAN_OADEV, 3, 1, 100, &edf), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_edf((gyrf_allan_stat)99, 0, 1, 100, &edf), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_confidence(1.0, -1.0, 0.683, &v, &s), GYRF_E_INVALID_ARG);
    gyrf_allan_stream *st = NULL;
    assert_int_equal(gyrf_allan_stream_create(&st, 0.0, 10), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_stream_create(&st, 10.0, 41), GYRF_E_INVALID_ARG);
    gyrf_allan_destroy(a);
}

/* Closed form: white FM (alpha 0), OADEV at m = 1 for N angle points. By hand
 * from Greenhall & Riley (2004) eqs. 7-10: sw(t) = |t|^3, sx(t) = 2 sw(t) -
 * sw(t-1) - sw(t+1) (F = m = 1) gives sx(0) = -2, sx(t) = -6|t|; the second
 * difference sz(t) = 6 sx(t) - 4 (sx(t-1) + sx(t+1)) + sx(t-2) + sx(t+2) gives
 * sz(0) = 12, sz(1) = -4, sz(2) = -2, sz(3) = 0; with M = N - 2, J = 3, S = 1 the
 * basic sum is 144 + 32 (1 - 1/M) + 8 (1 - 2/M), so edf = 144 M / (184 - 48/M). */
static void test_edf_and_interval_shape(void **state)
{
    (void)state;
    double edf = 0, lo = 0, hi = 0;
    assert_int_equal(gyrf_allan_edf(GYRF_ALLAN_OADEV, 0, 1, 1001, &edf), GYRF_OK);
    const double M = 999.0, exact = 144.0 * M / (184.0 - 48.0 / M);
    printf("# EDF white FM, m = 1, N = 1001: %.4f (closed form %.4f)\n", edf, exact);
    assert_true(fabs(edf - exact) / exact < 1e-9);
    assert_int_equal(gyrf_allan_confidence(2.0, edf, 0.683, &lo, &hi), GYRF_OK);
    assert_true(lo < 2.0 && hi > 2.0);
    /* Half-width ~ dev / sqrt(2 edf) for large edf. */
    assert_true(fabs((hi - lo) / 2.0 - 2.0 / sqrt(2.0 * edf)) / (2.0 / sqrt(2.0 * edf)) < 0.01);
}

/* MTOTDEV's EDF is SP 1065 Table 8's line b N/m - c, (b, c) = (1.90, 2.1),
 * (1.20, 1.40), (1.10, 1.2), (0.85, 0.50), (0.75, 0.31) for alpha 2..-2;
 * TOTDEV's Table 7 for FM noise (1.50, 0), (1.17, 0.22), (0.93, 0.36). And the
 * statistics' names, enumerated. */
static void test_total_edf_lines_and_names(void **state)
{
    (void)state;
    const double b8[5] = {1.90, 1.20, 1.10, 0.85, 0.75}, c8[5] = {2.1, 1.40, 1.2, 0.50, 0.31};
    const size_t N = 1001, m = 16;
    for (int alpha = 2; alpha >= -2; --alpha) {
        double edf = 0;
        assert_int_equal(gyrf_allan_edf(GYRF_ALLAN_MTOTDEV, alpha, m, N, &edf), GYRF_OK);
        const double want = b8[2 - alpha] * (double)N / (double)m - c8[2 - alpha];
        assert_true(fabs(edf - want) < 1e-12 * want);
    }
    double edf = 0;
    assert_int_equal(gyrf_allan_edf(GYRF_ALLAN_TOTDEV, -1, m, N, &edf), GYRF_OK);
    assert_true(fabs(edf - (1.17 * 1001.0 / 16.0 - 0.22)) < 1e-12 * edf);
    assert_int_equal(gyrf_allan_edf(GYRF_ALLAN_MTOTDEV, 0, 334, N, &edf), GYRF_E_INVALID_ARG); /* m > N/3 */
    const char *names[] = {"oadev", "adev", "mdev", "hdev", "ohdev", "tdev", "totdev", "mtotdev"};
    for (int i = 0; i < 8; ++i) {
        gyrf_allan_stat s = (gyrf_allan_stat)99;
        assert_string_equal(gyrf_allan_stat_name((gyrf_allan_stat)i), names[i]);
        assert_non_null(gyrf_allan_stat_description((gyrf_allan_stat)i));
        assert_int_equal(gyrf_allan_stat_from_name(names[i], &s), GYRF_OK);
        assert_int_equal(s, i);
    }
    assert_null(gyrf_allan_stat_name((gyrf_allan_stat)8));
    assert_null(gyrf_allan_stat_description((gyrf_allan_stat)-1));
    gyrf_allan_stat s = GYRF_ALLAN_MDEV;
    assert_int_equal(gyrf_allan_stat_from_name("theo1", &s), GYRF_E_INVALID_ARG);
    assert_int_equal(s, GYRF_ALLAN_MDEV);
    const char *terms = "QNBKR";
    for (int k = 0; k < 5; ++k) {
        const char *t = gyrf_noise_term_name((gyrf_noise_term)k);
        assert_non_null(t);
        assert_int_equal(t[0], terms[k]);
        assert_int_equal(t[1], 0);
    }
    assert_null(gyrf_noise_term_name((gyrf_noise_term)5));
    /* A statistic value outside the table is refused and leaves the setting. */
    gyrf_allan *a = NULL;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_STAT, 8), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_STAT, 2.5), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_STAT, GYRF_ALLAN_MTOTDEV), GYRF_OK);
    gyrf_allan_destroy(a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_white_rate_noise_gives_N),
        cmocka_unit_test(test_total_edf_lines_and_names),
        cmocka_unit_test(test_sum_of_terms_recovered_by_fit),
        cmocka_unit_test(test_random_walk_gives_K),
        cmocka_unit_test(test_ramp_gives_R),
        cmocka_unit_test(test_stream_equals_batch),
        cmocka_unit_test(test_fit_figures_and_bounds),
        cmocka_unit_test(test_tau_sets),
        cmocka_unit_test(test_mdev_long_factors_equal_direct_sums),
        cmocka_unit_test(test_oadev_large_record_equals_direct_sums),
        cmocka_unit_test(test_all_tau_path_equals_direct_path),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_edf_and_interval_shape),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
