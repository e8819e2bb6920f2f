/* General state-space drift models and the model from Allan terms, through
 * the C API: the Gauss-Markov part against the closed form of its Allan
 * variance, the KF against an exact two-state Kalman filter written here, the
 * UKF against the KF, the particle filters against the KF, the AR form
 * written as a state space against gyrf_create, and bad input. */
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

/* Terms of a MEMS gyro in deg/s base units (Q [deg], N [deg/sqrt(s)], B
 * [deg/s], K [deg/s/sqrt(s)], R [deg/s^2]) at 100 Hz; the floor at 300 s. */
static const double kTerms[5] = {0.0, 0.01, 0.004, 2e-4, 0.0};
static const double kRate = 100.0, kFloorTau = 300.0;

static gyrf_noise_model model_of(const double *terms, double floor_tau)
{
    gyrf_noise_model m;
    memset(&m, 0, sizeof m);
    m.struct_size = sizeof m;
    assert_int_equal(gyrf_model_from_noise(terms, floor_tau, NAN, kRate, &m), GYRF_OK);
    return m;
}

/* Exact AVAR at m samples of a sampled stationary AR(1) x_k = phi x_{k-1} + e
 * (stationary variance s2), as the rate: the variance of the difference of two
 * adjacent m-sample means over 2, from the autocovariance s2 phi^|j|. */
static double ar1_avar(double phi, double s2, long m)
{
    /* var(mean_1 - mean_2) = 2 var(mean) - 2 cov(mean_1, mean_2). */
    double var_mean = 0.0, cov = 0.0;
    for (long j = -(m - 1); j <= m - 1; ++j)
        var_mean += (double)(m - labs(j)) * pow(phi, (double)labs(j));
    var_mean *= s2 / ((double)m * (double)m);
    for (long j = 1; j <= 2 * m - 1; ++j) /* lag between x in block 2 and block 1 */
        cov += (double)(m - labs(j - m)) * pow(phi, (double)j);
    cov *= s2 / ((double)m * (double)m);
    return var_mean - cov;
}

static void test_gauss_markov_matches_the_floor(void **state)
{
    (void)state;
    const gyrf_noise_model m = model_of(kTerms, kFloorTau);
    /* IEEE 952 Annex C: the ADEV of a Gauss-Markov process peaks at about
     * 1.89 T with 0.618 s; flicker noise B has its floor at 0.664 B. */
    assert_true(fabs(m.gm_tau_s - kFloorTau / 1.8926) < 1e-3 * m.gm_tau_s);
    assert_true(fabs(m.gm_sigma - 0.664282 * kTerms[2] / 0.617364) < 1e-4 * m.gm_sigma);
    assert_true(fabs(m.gm_phi - exp(-1.0 / (kRate * m.gm_tau_s))) < 1e-15);
    assert_true(fabs(m.gm_var - m.gm_sigma * m.gm_sigma * (1 - m.gm_phi * m.gm_phi)) < 1e-12 * m.gm_var);
    /* The discrete process's exact ADEV peaks at the floor's tau and height. */
    double best = 0.0, best_tau = 0.0;
    for (long samples = 1000; samples <= 200000; samples = (long)(samples * 1.05)) {
        const double d = sqrt(ar1_avar(m.gm_phi, m.gm_sigma * m.gm_sigma, samples));
        if (d > best) {
            best = d;
            best_tau = (double)samples / kRate;
        }
    }
    assert_true(fabs(best - 0.664282 * kTerms[2]) < 2e-3 * best);
    assert_true(fabs(best_tau / kFloorTau - 1.0) < 0.05);
    /* N and K per sample; the state basis [drift, GM part]. */
    assert_true(fabs(m.var_v - kTerms[1] * kTerms[1] * kRate) < 1e-15);
    assert_true(fabs(m.rw_var - kTerms[3] * kTerms[3] / kRate) < 1e-20);
    assert_true(m.F[0] == 1.0 && m.F[2] == 0.0 && fabs(m.F[1] - (m.gm_phi - 1.0)) < 1e-18 && m.F[3] == m.gm_phi);
    assert_true(fabs(m.Q[0] - (m.rw_var + m.gm_var)) < 1e-20 && m.Q[1] == m.gm_var && m.Q[2] == m.gm_var);
}

/* The drift = random walk + GM part, measured in white noise. */
static void simulate(const gyrf_noise_model *m, size_t n, double *truth, double *y)
{
    double rw = 0.0, gm = m->gm_sigma * gauss();
    for (size_t k = 0; k < n; ++k) {
        rw += sqrt(m->rw_var) * gauss();
        gm = m->gm_phi * gm + sqrt(m->gm_var) * gauss();
        truth[k] = rw + gm;
        y[k] = truth[k] + sqrt(m->var_v) * gauss();
    }
}

/* An exact Kalman filter of the model in its natural basis [rw, gm] with
 * H = [1, 1], written out for 2 x 2: independent of the library's basis. */
static void reference_kalman(const gyrf_noise_model *m, const double *y, size_t n, double *z, double *sd)
{
    const double phi = m->gm_phi, s2 = m->gm_sigma * m->gm_sigma;
    const double bias_var = m->P0[0] - s2;
    double x0 = 0, x1 = 0, P00 = bias_var, P01 = 0, P11 = s2;
    for (size_t k = 0; k < n; ++k) {
        /* predict: F = diag(1, phi), Q = diag(rw, gm) */
        x1 *= phi;
        P01 *= phi;
        P11 = phi * phi * P11 + m->gm_var;
        P00 += m->rw_var;
        /* update with H = [1, 1] */
        const double S = P00 + 2 * P01 + P11 + m->var_v;
        const double k0 = (P00 + P01) / S, k1 = (P01 + P11) / S;
        const double e = y[k] - (x0 + x1);
        x0 += k0 * e;
        x1 += k1 * e;
        const double h0 = P00 + P01, h1 = P01 + P11; /* P H' */
        P00 -= k0 * h0;
        P01 -= k0 * h1;
        P11 -= k1 * h1;
        z[k] = x0 + x1;
        sd[k] = sqrt(P00 + 2 * P01 + P11);
    }
}

static gyrf_estimator *create(gyrf_method method, const gyrf_noise_model *m)
{
    gyrf_estimator *g = NULL;
    assert_int_equal(gyrf_create_state_space(&g, method, 1, 2, m->F, m->Q, m->P0, &m->var_v, kRate), GYRF_OK);
    return g;
}

static double run(gyrf_estimator *g, const double *y, size_t n, double *z, double *sd)
{
    gyrf_state s;
    s.struct_size = sizeof s;
    for (size_t k = 0; k < n; ++k) {
        assert_int_equal(gyrf_push_sample(g, (double)k / kRate, &y[k]), GYRF_OK);
        assert_int_equal(gyrf_estimate(g, 0, &s), GYRF_OK);
        z[k] = s.drift;
        if (sd)
            sd[k] = s.drift_std;
    }
    return s.drift;
}

static void test_kalman_and_ukf_equal_the_exact_filter(void **state)
{
    (void)state;
    rng_state = 11;
    const gyrf_noise_model m = model_of(kTerms, kFloorTau);
    const size_t n = 20000;
    double *truth = malloc(n * sizeof *truth), *y = malloc(n * sizeof *y), *zr = malloc(n * sizeof *zr),
           *sr = malloc(n * sizeof *sr), *z = malloc(n * sizeof *z), *sd = malloc(n * sizeof *sd);
    simulate(&m, n, truth, y);
    reference_kalman(&m, y, n, zr, sr);
    const gyrf_method methods[2] = {GYRF_METHOD_KF, GYRF_METHOD_UKF};
    for (int i = 0; i < 2; ++i) {
        gyrf_estimator *g = create(methods[i], &m);
        run(g, y, n, z, sd);
        double worst = 0.0, worst_sd = 0.0;
        for (size_t k = 0; k < n; ++k) {
            worst = fmax(worst, fabs(z[k] - zr[k]) / sr[k]);
            worst_sd = fmax(worst_sd, fabs(sd[k] / sr[k] - 1.0));
        }
        /* KF: the same filter in another basis, to rounding; the UKF is exact
         * for a linear model (its sigma-point spread at alpha = 1e-3 costs
         * digits). */
        assert_true(worst < (i == 0 ? 1e-8 : 1e-4));
        assert_true(worst_sd < (i == 0 ? 1e-8 : 1e-4));
        gyrf_destroy(g);
    }
    free(truth), free(y), free(zr), free(sr), free(z), free(sd);
}

static void test_particle_filters_follow_the_kalman_filter(void **state)
{
    (void)state;
    rng_state = 12;
    const gyrf_noise_model m = model_of(kTerms, kFloorTau);
    const size_t n = 5000;
    double *truth = malloc(n * sizeof *truth), *y = malloc(n * sizeof *y), *zr = malloc(n * sizeof *zr),
           *sr = malloc(n * sizeof *sr), *z = malloc(n * sizeof *z);
    simulate(&m, n, truth, y);
    reference_kalman(&m, y, n, zr, sr);
    double kf_mse = 0.0;
    for (size_t k = n / 2; k < n; ++k)
        kf_mse += (zr[k] - truth[k]) * (zr[k] - truth[k]);
    kf_mse /= (double)(n - n / 2);
    const gyrf_method methods[3] = {GYRF_METHOD_PF, GYRF_METHOD_RPF, GYRF_METHOD_OPF};
    for (int i = 0; i < 3; ++i) {
        gyrf_estimator *g = create(methods[i], &m);
        assert_int_equal(gyrf_set_param(g, GYRF_PARAM_PARTICLES, 500), GYRF_OK);
        run(g, y, n, z, NULL);
        double mse = 0.0, dev = 0.0;
        for (size_t k = n / 2; k < n; ++k) {
            mse += (z[k] - truth[k]) * (z[k] - truth[k]);
            dev += (z[k] - zr[k]) * (z[k] - zr[k]);
        }
        mse /= (double)(n - n / 2);
        dev /= (double)(n - n / 2);
        /* The KF's estimate is the posterior mean: a particle filter's
         * estimate stays within a fraction of its posterior sd of it (the
         * error against the truth is no use here: one realisation of a drift
         * correlated over 10^4 samples decides it more than the filter). */
        printf("# %s: rmse %.4g (kf %.4g), rms difference from kf %.3g posterior sd\n", gyrf_method_name(methods[i]),
               sqrt(mse), sqrt(kf_mse), sqrt(dev) / sr[n - 1]);
        assert_true(sqrt(dev) < 0.3 * sr[n - 1]);
        gyrf_destroy(g);
    }
    free(truth), free(y), free(zr), free(sr), free(z);
}

static void test_ar_model_as_a_state_space(void **state)
{
    (void)state;
    /* AR(2) of the method paper in companion form: F = [[a1, a2], [1, 0]],
     * Q = var_w e1 e1', P0 its stationary covariance (Toeplitz of
     * gamma0 = (1 - a2) q / ((1 + a2)((1 - a2)^2 - a1^2)), gamma1 = a1 gamma0 / (1 - a2)). */
    const double a[2] = {0.5235, -0.2411}, q = 1.0, r = 0.5;
    const double g0 = (1 - a[1]) * q / ((1 + a[1]) * ((1 - a[1]) * (1 - a[1]) - a[0] * a[0]));
    const double g1 = a[0] * g0 / (1 - a[1]);
    const double F[4] = {a[0], a[1], 1, 0}, Q[4] = {q, 0, 0, 0}, P0[4] = {g0, g1, g1, g0};
    rng_state = 13;
    const size_t n = 3000;
    double y[3000], z1[3000], z2[3000];
    for (size_t k = 0; k < n; ++k)
        y[k] = 2.0 * gauss();
    for (int method = GYRF_METHOD_KF; method <= GYRF_METHOD_UKF; ++method) {
        gyrf_estimator *ss = NULL, *ar = NULL;
        assert_int_equal(gyrf_create_state_space(&ss, (gyrf_method)method, 1, 2, F, Q, P0, &r, 10.0), GYRF_OK);
        assert_int_equal(gyrf_create(&ar, (gyrf_method)method, 1, a, 2, &q, &r, 10.0, 0), GYRF_OK);
        size_t order = 0;
        assert_int_equal(gyrf_shape(ss, NULL, NULL, &order), GYRF_OK);
        assert_int_equal(order, 2);
        assert_int_equal(gyrf_push_block(ss, y, n, z1), GYRF_OK);
        assert_int_equal(gyrf_push_block(ar, y, n, z2), GYRF_OK);
        for (size_t k = 0; k < n; ++k)
            assert_true(fabs(z1[k] - z2[k]) < 1e-9);
        gyrf_destroy(ss);
        gyrf_destroy(ar);
    }
}

static void test_random_walk_has_no_horizon(void **state)
{
    (void)state;
    const gyrf_noise_model m = model_of(kTerms, kFloorTau);
    gyrf_estimator *g = create(GYRF_METHOD_KF, &m);
    double y = 0.1;
    assert_int_equal(gyrf_push_sample(g, 0.0, &y), GYRF_OK);
    assert_int_equal(gyrf_push_sample(g, 100.0, &y), GYRF_OK); /* 1e4 periods: bridged by prediction */
    gyrf_state s;
    s.struct_size = sizeof s;
    assert_int_equal(gyrf_estimate(g, 0, &s), GYRF_OK);
    assert_int_equal(s.predicted_steps, 9999);
    assert_int_equal(s.prior_resets, 0);
    /* 2^21 periods: a random walk never forgets its start: refused. */
    assert_int_equal(gyrf_push_sample(g, 100.0 + 2097152.0 / kRate, &y), GYRF_E_BAD_DATA);
    gyrf_destroy(g);
}

static void test_bad_input(void **state)
{
    (void)state;
    gyrf_noise_model m;
    memset(&m, 0, sizeof m);
    m.struct_size = sizeof m;
    const double negative[5] = {0, -1e-3, 0, 0, 0}, zero[5] = {0, 0, 0, 0, 0}, inf[5] = {0, INFINITY, 0, 0, 0};
    assert_int_equal(gyrf_model_from_noise(negative, 1.0, NAN, 100.0, &m), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_model_from_noise(zero, 1.0, NAN, 100.0, &m), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_model_from_noise(inf, 1.0, NAN, 100.0, &m), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_model_from_noise(kTerms, 1.0, NAN, 0.0, &m), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_model_from_noise(NULL, 1.0, NAN, 100.0, &m), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_model_from_noise(kTerms, 1.0, NAN, 100.0, NULL), GYRF_E_INVALID_ARG);
    /* No floor: no Gauss-Markov part. */
    assert_int_equal(gyrf_model_from_noise(kTerms, NAN, NAN, 100.0, &m), GYRF_OK);
    assert_true(m.gm_sigma == 0.0 && m.gm_var == 0.0 && m.Q[3] == 0.0);
    gyrf_estimator *g = create(GYRF_METHOD_RPF, &m); /* a semi-definite P0 and Q are fine */
    double y = 0.0;
    assert_int_equal(gyrf_push_sample(g, 0.0, &y), GYRF_OK);
    gyrf_destroy(g);
    /* An older caller's smaller struct is filled up to its size. */
    gyrf_noise_model older;
    memset(&older, 0xAB, sizeof older);
    older.struct_size = offsetof(gyrf_noise_model, Q); /* a struct ending after F */
    assert_int_equal(gyrf_model_from_noise(kTerms, kFloorTau, NAN, 100.0, &older), GYRF_OK);
    assert_true(older.F[0] == 1.0);
    for (size_t i = offsetof(gyrf_noise_model, Q); i < sizeof older; ++i)
        assert_int_equal(((const unsigned char *)&older)[i], 0xAB);

    const double F[4] = {1, 0, 0, 0.5}, Qbad[4] = {1, 2, 2, 1} /* eigenvalue -1 */, Qasym[4] = {1, 0.5, 0, 1},
                 P0[4] = {1, 0, 0, 1}, r = 1.0, r0 = 0.0;
    gyrf_estimator *h = (gyrf_estimator *)(void *)&m;
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_KF, 1, 2, F, Qbad, P0, &r, 10.0), GYRF_E_INVALID_ARG);
    assert_null(h);
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_KF, 1, 2, F, Qasym, P0, &r, 10.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_KF, 1, 2, F, P0, Qbad, &r, 10.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_PF, 1, 2, F, P0, P0, &r0, 10.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_KF, 1, 0, F, P0, P0, &r, 10.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_KF, 17, 2, F, P0, P0, &r, 10.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_KF, 1, 2, F, P0, P0, &r, -1.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_KF, 1, 2, NULL, P0, P0, &r, 10.0), GYRF_E_INVALID_ARG);
    const double Fnan[4] = {NAN, 0, 0, 0};
    assert_int_equal(gyrf_create_state_space(&h, GYRF_METHOD_KF, 1, 2, Fnan, P0, P0, &r, 10.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_create_state_space(&h, (gyrf_method)99, 1, 2, F, P0, P0, &r, 10.0), GYRF_E_INVALID_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gauss_markov_matches_the_floor),
        cmocka_unit_test(test_kalman_and_ukf_equal_the_exact_filter),
        cmocka_unit_test(test_particle_filters_follow_the_kalman_filter),
        cmocka_unit_test(test_ar_model_as_a_state_space),
        cmocka_unit_test(test_random_walk_has_no_horizon),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
