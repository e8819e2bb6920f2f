/* AR identification through the public C API, against statsmodels/numpy
 * fixtures (tests/fixtures/make_fixtures.py) and closed forms. */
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

#include "fixture.h"

static double get(const gyrf_ar *ar, gyrf_ar_value key)
{
    double v = NAN;
    assert_int_equal(gyrf_ar_get(ar, key, &v), GYRF_OK);
    return v;
}

static size_t get_array(const gyrf_ar *ar, gyrf_ar_array key, double *out, size_t cap)
{
    size_t count = 0;
    assert_int_equal(gyrf_ar_get_array(ar, key, out, cap, &count), GYRF_OK);
    assert_true(count <= cap);
    return count;
}

/* Identify with a fixed order and method; returns the handle. */
static gyrf_ar *identify_fixed(const double *x, size_t n, gyrf_ar_method m, size_t p)
{
    gyrf_ar *ar = NULL;
    assert_int_equal(gyrf_ar_create(&ar), GYRF_OK);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_METHOD, m), GYRF_OK);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_ORDER, (double)p), GYRF_OK);
    gyrf_status st = gyrf_ar_identify(ar, x, n, 10.0);
    if (st != GYRF_OK)
        fprintf(stderr, "identify: %s: %s\n", gyrf_strerror(st), gyrf_ar_last_error(ar));
    assert_int_equal(st, GYRF_OK);
    return ar;
}

/* Yule-Walker and Burg coefficients and noise variance to 1e-8 relative:
 * both are closed-form recursions on the same data, so only rounding separates
 * them from statsmodels (observed differences ~1e-14). */
static void check_conditional(const char *tag, size_t p)
{
    char series[64], expected[64];
    snprintf(series, sizeof series, "%s.csv", tag);
    snprintf(expected, sizeof expected, "%s_expected.txt", tag);
    size_t n = 0;
    double *x = fixture_column(series, 0, &n);
    assert_non_null(x);
    double ref[8], got[8];

    gyrf_ar *ar = identify_fixed(x, n, GYRF_AR_YULE_WALKER, p);
    assert_int_equal(fixture_expected(expected, "yw_coef", ref, 8), p);
    assert_int_equal(get_array(ar, GYRF_AR_COEF, got, 8), p);
    for (size_t i = 0; i < p; ++i)
        assert_true(close_rel(got[i], ref[i], 1e-8));
    assert_true(close_rel(get(ar, GYRF_AR_NOISE_VAR), fixture_scalar(expected, "yw_var_w"), 1e-8));
    assert_true(close_rel(get(ar, GYRF_AR_MEAN), fixture_scalar(expected, "mean"), 1e-12));
    assert_true(get(ar, GYRF_AR_MEASUREMENT_VAR) == 0.0);
    /* ADF and Jarque-Bera of the pre-treated series, as statsmodels. */
    assert_true(close_rel(get(ar, GYRF_AR_ADF_STAT), fixture_scalar(expected, "adf_stat"), 1e-8));
    assert_true(fabs(get(ar, GYRF_AR_ADF_P) - fixture_scalar(expected, "adf_p")) < 1e-10);
    assert_true(get(ar, GYRF_AR_ADF_LAGS) == fixture_scalar(expected, "adf_lags"));
    assert_true(close_rel(get(ar, GYRF_AR_JB_STAT), fixture_scalar(expected, "jb_stat"), 1e-8));
    assert_true(close_rel(get(ar, GYRF_AR_JB_P), fixture_scalar(expected, "jb_p"), 1e-8));
    gyrf_ar_destroy(ar);

    ar = identify_fixed(x, n, GYRF_AR_BURG, p);
    assert_int_equal(fixture_expected(expected, "burg_coef", ref, 8), p);
    get_array(ar, GYRF_AR_COEF, got, 8);
    for (size_t i = 0; i < p; ++i)
        assert_true(close_rel(got[i], ref[i], 1e-8));
    assert_true(close_rel(get(ar, GYRF_AR_NOISE_VAR), fixture_scalar(expected, "burg_var_w"), 1e-8));
    gyrf_ar_destroy(ar);

    /* Least squares equals numpy's lstsq on the lagged values; var_w = RSS/(n-p);
     * Ljung-Box of its residuals equals statsmodels' acorr_ljungbox(lags=10, model_df=p). */
    ar = identify_fixed(x, n, GYRF_AR_LEAST_SQUARES, p);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_LJUNG_BOX_LAGS, 10), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_OK);
    assert_int_equal(fixture_expected(expected, "ls_coef", ref, 8), p);
    get_array(ar, GYRF_AR_COEF, got, 8);
    for (size_t i = 0; i < p; ++i)
        assert_true(close_rel(got[i], ref[i], 1e-8));
    assert_true(close_rel(get(ar, GYRF_AR_NOISE_VAR), fixture_scalar(expected, "ls_rss") / (double)(n - p), 1e-8));
    assert_true(get(ar, GYRF_AR_LJUNG_BOX_LAGS) == 10.0);
    assert_true(close_rel(get(ar, GYRF_AR_LJUNG_BOX_Q), fixture_scalar(expected, "ls_ljung_box_q10"), 1e-8));
    assert_true(close_rel(get(ar, GYRF_AR_LJUNG_BOX_P), fixture_scalar(expected, "ls_ljung_box_p10"), 1e-8));
    gyrf_ar_destroy(ar);
    free(x);
}

static void test_ar2_conditional_estimators(void **state)
{
    (void)state;
    check_conditional("ar2", 2);
}

static void test_ar4_conditional_estimators(void **state)
{
    (void)state;
    check_conditional("ar4", 4);
}

static void test_adf_interior_p_value(void **state)
{
    (void)state;
    /* Near unit root, 300 samples: p-value ~0.14, on MacKinnon's large-p branch. */
    check_conditional("ar1_near_unit", 1);
}

/* Order selection: with the true order among 1..10, BIC picks it on 3000
 * samples for every estimator (BIC is consistent). AIC is not: on ar3 it picks
 * 4, and so does statsmodels' ar_select_order (fixture sm_select_aic), which
 * the least-squares selection reproduces; on ar1 both pick the truth. */
static void check_selects(const char *tag, size_t true_p, gyrf_ar_method m, gyrf_criterion c)
{
    char series[64];
    snprintf(series, sizeof series, "%s.csv", tag);
    size_t n = 0;
    double *x = fixture_column(series, 0, &n);
    assert_non_null(x);
    gyrf_ar *ar = NULL;
    assert_int_equal(gyrf_ar_create(&ar), GYRF_OK);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_METHOD, m), GYRF_OK);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_MAX_ORDER, m == GYRF_AR_MAX_LIKELIHOOD ? 4 : 10), GYRF_OK);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_CRITERION, c), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, x, n, 100.0), GYRF_OK);
    assert_int_equal((int)get(ar, GYRF_AR_ORDER), (int)true_p);
    double crit[16];
    size_t k = get_array(ar, GYRF_AR_CRITERION_BY_ORDER, crit, 16);
    assert_int_equal(k, m == GYRF_AR_MAX_LIKELIHOOD ? 4 : 10);
    for (size_t i = 0; i < k; ++i)
        assert_true(crit[true_p - 1] <= crit[i]);
    assert_true(get(ar, GYRF_AR_STATIONARY) == 1.0);
    gyrf_ar_destroy(ar);
    free(x);
}

static void test_order_selection(void **state)
{
    (void)state;
    const gyrf_ar_method methods[] = {GYRF_AR_YULE_WALKER, GYRF_AR_BURG, GYRF_AR_LEAST_SQUARES};
    for (int i = 0; i < 3; ++i) {
        check_selects("ar1", 1, methods[i], GYRF_CRITERION_BIC);
        check_selects("ar3", 3, methods[i], GYRF_CRITERION_BIC);
        check_selects("ar1", 1, methods[i], GYRF_CRITERION_AIC);
    }
    assert_true(fixture_scalar("ar3_expected.txt", "sm_select_bic") == 3.0);
    check_selects("ar3", (size_t)fixture_scalar("ar3_expected.txt", "sm_select_aic"), GYRF_AR_LEAST_SQUARES,
                  GYRF_CRITERION_AIC);
    check_selects("ar1", 1, GYRF_AR_MAX_LIKELIHOOD, GYRF_CRITERION_BIC);
    check_selects("ar3", 3, GYRF_AR_MAX_LIKELIHOOD, GYRF_CRITERION_BIC);
}

/* Exact Kalman filter against statsmodels' state-space filter at the true
 * parameters of the paper's AR(2) in noise: to 1e-10 (both are exact
 * recursions from the same stationary prior). */
static void test_kalman_filter_matches_reference(void **state)
{
    (void)state;
    size_t n = 0, nr = 0, ns = 0;
    double *y = fixture_column("ar2_noise.csv", 0, &n);
    double *zref = fixture_column("ar2_noise_kf.csv", 0, &nr);
    double *sdref = fixture_column("ar2_noise_kf.csv", 1, &ns);
    assert_int_equal(n, 5000);
    assert_int_equal(nr, n);
    double a[2];
    assert_int_equal(fixture_expected("ar2_noise_expected.txt", "truth_coef", a, 2), 2);
    const double qw = fixture_scalar("ar2_noise_expected.txt", "truth_var_w");
    const double rv = fixture_scalar("ar2_noise_expected.txt", "truth_var_v");
    double *z = malloc(n * sizeof *z), *sd = malloc(n * sizeof *sd);
    double loglik = 0;
    assert_int_equal(gyrf_ar_kalman_filter(a, 2, qw, rv, y, n, z, sd, &loglik), GYRF_OK);
    double worst = 0, worst_sd = 0;
    for (size_t k = 0; k < n; ++k) {
        worst = fmax(worst, fabs(z[k] - zref[k]));
        worst_sd = fmax(worst_sd, fabs(sd[k] - sdref[k]));
    }
    assert_true(worst < 1e-10);
    assert_true(worst_sd < 1e-10);
    assert_true(close_rel(loglik, fixture_scalar("ar2_noise_expected.txt", "kf_loglik"), 1e-10));
    /* NULL outputs are allowed. */
    assert_int_equal(gyrf_ar_kalman_filter(a, 2, qw, rv, y, n, NULL, NULL, NULL), GYRF_OK);
    /* Bad models and data. */
    const double unstable[2] = {1.2, 0.1};
    assert_int_equal(gyrf_ar_kalman_filter(unstable, 2, qw, rv, y, n, z, sd, NULL), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_kalman_filter(a, 0, qw, rv, y, n, z, sd, NULL), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_kalman_filter(a, 2, -1.0, rv, y, n, z, sd, NULL), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_kalman_filter(a, 2, qw, rv, y, 0, z, sd, NULL), GYRF_E_INVALID_ARG);
    y[7] = NAN;
    assert_int_equal(gyrf_ar_kalman_filter(a, 2, qw, rv, y, n, z, sd, NULL), GYRF_E_BAD_DATA);
    free(y);
    free(zref);
    free(sdref);
    free(z);
    free(sd);
}

/* ML of AR(2) + white noise on 5000 samples. Two independent yardsticks:
 * (1) every estimate lies within 3 of its own standard errors of the truth;
 * (2) the maximum equals statsmodels' SARIMAX(2,0,0, measurement_error) fit:
 *     same likelihood (our lnL >= theirs - 1e-6: we may only do better) and the
 *     same point to 1e-3 relative (statsmodels' L-BFGS stops at pgtol 1e-10 on a
 *     flat ridge; both sit on the same optimum). */
static void test_ml_recovers_noisy_ar2(void **state)
{
    (void)state;
    size_t n = 0;
    double *y = fixture_column("ar2_noise.csv", 0, &n);
    const char *E = "ar2_noise_expected.txt";
    gyrf_ar *ar = identify_fixed(y, n, GYRF_AR_MAX_LIKELIHOOD, 2);
    double a[2], se[2], truth[2], sm[2];
    get_array(ar, GYRF_AR_COEF, a, 2);
    get_array(ar, GYRF_AR_COEF_SE, se, 2);
    fixture_expected(E, "truth_coef", truth, 2);
    fixture_expected(E, "sm_ml_coef", sm, 2);
    const double qw = get(ar, GYRF_AR_NOISE_VAR), qw_se = get(ar, GYRF_AR_NOISE_VAR_SE);
    const double rv = get(ar, GYRF_AR_MEASUREMENT_VAR), rv_se = get(ar, GYRF_AR_MEASUREMENT_VAR_SE);
    printf("# ML a = %.6f (se %.4f), %.6f (se %.4f); var_w = %.5f (se %.4f); var_v = %.5f (se %.4f)\n",
           a[0], se[0], a[1], se[1], qw, qw_se, rv, rv_se);
    for (int i = 0; i < 2; ++i) {
        assert_true(isfinite(se[i]) && se[i] > 0);
        assert_true(fabs(a[i] - truth[i]) < 3 * se[i]);
        assert_true(close_rel(a[i], sm[i], 1e-3));
    }
    assert_true(fabs(qw - fixture_scalar(E, "truth_var_w")) < 3 * qw_se);
    assert_true(fabs(rv - fixture_scalar(E, "truth_var_v")) < 3 * rv_se);
    assert_true(close_rel(qw, fixture_scalar(E, "sm_ml_var_w"), 1e-3));
    assert_true(close_rel(rv, fixture_scalar(E, "sm_ml_var_v"), 1e-3));
    assert_true(get(ar, GYRF_AR_LOGLIK) >= fixture_scalar(E, "sm_ml_loglik") - 1e-6);
    assert_true(get(ar, GYRF_AR_LOGLIK) - fixture_scalar(E, "sm_ml_loglik") < 1e-3);
    /* (3) the standard errors equal the observed information's of statsmodels'
     * likelihood (its central-difference Hessian at its optimum, inverted): to
     * 1e-3 relative (1e-4 seen; the two optima are 1e-3 apart). */
    double sm_se[2];
    fixture_expected(E, "sm_ml_coef_se", sm_se, 2);
    const double ref_se[4] = {sm_se[0], sm_se[1], fixture_scalar(E, "sm_ml_var_w_se"), fixture_scalar(E, "sm_ml_var_v_se")};
    const double our_se[4] = {se[0], se[1], qw_se, rv_se};
    for (int i = 0; i < 4; ++i) {
        printf("# se %d: %.6g, statsmodels' likelihood %.6g (rel %.1e)\n", i, our_se[i], ref_se[i],
               fabs(our_se[i] - ref_se[i]) / ref_se[i]);
        assert_true(close_rel(our_se[i], ref_se[i], 1e-3));
    }
    gyrf_ar_destroy(ar);
    free(y);
}

/* Companion form, closed form for p = 3. */
static void test_state_space(void **state)
{
    (void)state;
    const double a[3] = {0.5, -0.25, 0.125};
    double A[9], Q[9], C[3];
    assert_int_equal(gyrf_ar_state_space(a, 3, 2.0, A, Q, C), GYRF_OK);
    const double Aref[9] = {0.5, -0.25, 0.125, 1, 0, 0, 0, 1, 0};
    const double Qref[9] = {2, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < 9; ++i) {
        assert_true(A[i] == Aref[i]);
        assert_true(Q[i] == Qref[i]);
    }
    assert_true(C[0] == 1 && C[1] == 0 && C[2] == 0);
    assert_int_equal(gyrf_ar_state_space(a, 0, 2.0, A, Q, C), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_state_space(a, 65, 2.0, A, Q, C), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_state_space(NULL, 3, 2.0, A, Q, C), GYRF_E_INVALID_ARG);
}

/* Characteristic roots of AR(2) z_k = 0.5235 z_{k-1} - 0.2411 z_{k-2}: the
 * roots of z^2 - 0.5235 z + 0.2411 are complex with modulus sqrt(0.2411). */
static void test_roots_closed_form(void **state)
{
    (void)state;
    size_t n = 0;
    double *x = fixture_column("ar2.csv", 0, &n);
    gyrf_ar *ar = identify_fixed(x, n, GYRF_AR_YULE_WALKER, 2);
    double a[2], mod[2], re[2], im[2];
    get_array(ar, GYRF_AR_COEF, a, 2);
    get_array(ar, GYRF_AR_ROOTS_MODULUS, mod, 2);
    get_array(ar, GYRF_AR_ROOTS_REAL, re, 2);
    get_array(ar, GYRF_AR_ROOTS_IMAG, im, 2);
    /* Estimated a gives complex roots too: modulus sqrt(-a2), real part a1/2. */
    assert_true(a[0] * a[0] + 4 * a[1] < 0);
    for (int i = 0; i < 2; ++i) {
        assert_true(close_rel(mod[i], sqrt(-a[1]), 1e-12));
        assert_true(close_rel(re[i], a[0] / 2, 1e-12));
    }
    assert_true(close_rel(fabs(im[0]), sqrt(-(a[0] * a[0] + 4 * a[1])) / 2, 1e-12));
    assert_true(im[0] == -im[1]);
    assert_true(close_rel(get(ar, GYRF_AR_MAX_ROOT_MODULUS), sqrt(-a[1]), 1e-12));
    assert_true(get(ar, GYRF_AR_STATIONARY) == 1.0);
    gyrf_ar_destroy(ar);
    free(x);
}

/* Outliers: spikes put at known places are found exactly there, replaced by
 * REPLACE and refused by REJECT. */
static void test_outliers(void **state)
{
    (void)state;
    size_t n = 0;
    double *x = fixture_column("ar2.csv", 0, &n);
    const size_t where[3] = {100, 777, 1500};
    for (int i = 0; i < 3; ++i)
        x[where[i]] += (i % 2 ? -1 : 1) * 40.0; /* ~30 standard deviations */
    gyrf_ar *ar = NULL;
    assert_int_equal(gyrf_ar_create(&ar), GYRF_OK);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_ORDER, 2), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_OK);
    size_t idx[8], count = 0;
    assert_int_equal(gyrf_ar_outlier_indices(ar, NULL, 0, &count), GYRF_OK);
    assert_int_equal(count, 3);
    assert_int_equal(gyrf_ar_outlier_indices(ar, idx, 8, &count), GYRF_OK);
    for (int i = 0; i < 3; ++i)
        assert_int_equal(idx[i], where[i]);
    assert_true(get(ar, GYRF_AR_OUTLIER_COUNT) == 3.0);
    /* FLAG leaves the data alone: the pre-treated series keeps the spike. */
    double *pre = malloc(n * sizeof *pre);
    get_array(ar, GYRF_AR_PRETREATED, pre, n);
    assert_true(pre[100] > 30.0);
    const double flagged_var = get(ar, GYRF_AR_NOISE_VAR);

    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_OUTLIERS, GYRF_OUTLIERS_REPLACE), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_OK);
    get_array(ar, GYRF_AR_PRETREATED, pre, n);
    assert_true(fabs(pre[100]) < 5.0);
    assert_true(get(ar, GYRF_AR_NOISE_VAR) < flagged_var);

    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_OUTLIERS, GYRF_OUTLIERS_REJECT), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_E_BAD_DATA);
    assert_non_null(strstr(gyrf_ar_last_error(ar), "first at sample 100"));
    /* The previous result survives the failed call. */
    assert_true(get(ar, GYRF_AR_OUTLIER_COUNT) == 3.0);

    /* Without spikes, a Gaussian series of 2000 has no 5-sigma outlier. */
    x[100] -= 40.0;
    x[777] += 40.0;
    x[1500] -= 40.0;
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_OK);
    assert_true(get(ar, GYRF_AR_OUTLIER_COUNT) == 0.0);
    gyrf_ar_destroy(ar);
    free(pre);
    free(x);
}

/* Linear detrending removes exactly the least-squares line (numpy polyfit). */
static void test_linear_detrend(void **state)
{
    (void)state;
    size_t n = 0;
    double *x = fixture_column("ar2.csv", 0, &n);
    const double slope = 0.05; /* units per second at 10 Hz */
    for (size_t k = 0; k < n; ++k)
        x[k] += 3.0 + slope * (double)k / 10.0;
    gyrf_ar *ar = NULL;
    assert_int_equal(gyrf_ar_create(&ar), GYRF_OK);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_ORDER, 2), GYRF_OK);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_DETREND, GYRF_DETREND_LINEAR), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_OK);
    const double expected = slope + fixture_scalar("ar2_expected.txt", "slope_per_s_at_10hz");
    assert_true(close_rel(get(ar, GYRF_AR_TREND_SLOPE), expected, 1e-9));
    /* The AR fit is that of the series without the line, close to the mean-removed fit. */
    double a[2];
    get_array(ar, GYRF_AR_COEF, a, 2);
    assert_true(fabs(a[0] - 0.4998) < 0.01);
    gyrf_ar_destroy(ar);
    free(x);
}

/* Bad input: clear statuses, messages with detail, and the previous result kept. */
static void test_bad_input(void **state)
{
    (void)state;
    size_t n = 0;
    double *x = fixture_column("ar2.csv", 0, &n);
    gyrf_ar *ar = NULL;
    assert_int_equal(gyrf_ar_create(&ar), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_OK);
    const double order_before = get(ar, GYRF_AR_ORDER);

    assert_int_equal(gyrf_ar_identify(NULL, x, n, 10.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_identify(ar, NULL, n, 10.0), GYRF_E_INVALID_ARG);
    assert_non_null(strstr(gyrf_ar_last_error(ar), "'x'"));
    assert_int_equal(gyrf_ar_identify(ar, x, n, 0.0), GYRF_E_INVALID_ARG);
    assert_non_null(strstr(gyrf_ar_last_error(ar), "rate_hz"));
    assert_int_equal(gyrf_ar_identify(ar, x, n, -5.0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_identify(ar, x, n, NAN), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_identify(ar, x, 0, 10.0), GYRF_E_NOT_ENOUGH_DATA);

    const double saved = x[17];
    x[17] = NAN;
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_E_BAD_DATA);
    assert_non_null(strstr(gyrf_ar_last_error(ar), "sample 17"));
    x[17] = INFINITY;
    assert_int_equal(gyrf_ar_identify(ar, x, n, 10.0), GYRF_E_BAD_DATA);
    x[17] = saved;

    /* Fewer samples than the order needs. */
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_ORDER, 8), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, x, 20, 10.0), GYRF_E_NOT_ENOUGH_DATA);
    assert_non_null(strstr(gyrf_ar_last_error(ar), "27"));

    /* Settings out of range are refused and leave the setting as it was. */
    double v = 0;
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_ORDER, 65), GYRF_E_INVALID_ARG);
    assert_non_null(strstr(gyrf_ar_last_error(ar), "order"));
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_MAX_ORDER, 0), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_ORDER, 2.5), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_METHOD, 7), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_OUTLIER_THRESHOLD, NAN), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_set_param(ar, (gyrf_ar_param)99, 1), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_get_param(ar, GYRF_AR_PARAM_ORDER, &v), GYRF_OK);
    assert_true(v == 8.0);
    double lo = 0, hi = 0;
    assert_int_equal(gyrf_ar_param_bounds(GYRF_AR_PARAM_ORDER, &lo, &hi), GYRF_OK);
    assert_true(lo == 0 && hi == 64);

    /* A constant series. */
    double flat[100];
    for (int i = 0; i < 100; ++i)
        flat[i] = 3.25;
    assert_int_equal(gyrf_ar_set_param(ar, GYRF_AR_PARAM_ORDER, 2), GYRF_OK);
    assert_int_equal(gyrf_ar_identify(ar, flat, 100, 10.0), GYRF_E_BAD_DATA);

    /* After all that, the first result is intact. */
    assert_true(get(ar, GYRF_AR_ORDER) == order_before);
    size_t count = 0;
    assert_int_equal(gyrf_ar_get_array(ar, GYRF_AR_COEF, NULL, 0, &count), GYRF_OK);
    assert_int_equal(count, (size_t)order_before);
    assert_int_equal(gyrf_ar_get_array(ar, GYRF_AR_COEF, NULL, 0, NULL), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_ar_get(ar, (gyrf_ar_value)999, &v), GYRF_E_INVALID_ARG);
    gyrf_ar_destroy(ar);
    free(x);
}

/* The AR families' names are the documented ones, in the pinned order, and
 * the reverse lookup takes them back (gyrf-ar.h). */
static void test_family_names(void **state)
{
    (void)state;
    const char *methods[] = {"yw", "burg", "ls", "ml", NULL}, *criteria[] = {"aic", "bic", NULL};
    const char *detrends[] = {"none", "mean", "linear", NULL}, *modes[] = {"off", "flag", "replace", "reject", NULL};
    for (int i = 0; methods[i] || gyrf_ar_method_name((gyrf_ar_method)i); ++i) {
        assert_non_null(methods[i]);
        assert_string_equal(gyrf_ar_method_name((gyrf_ar_method)i), methods[i]);
        gyrf_ar_method m = (gyrf_ar_method)99;
        assert_int_equal(gyrf_ar_method_from_name(methods[i], &m), GYRF_OK);
        assert_int_equal(m, i);
        assert_non_null(gyrf_ar_method_description((gyrf_ar_method)i));
    }
    assert_string_equal(gyrf_ar_method_description(GYRF_AR_MAX_LIKELIHOOD), "exact maximum likelihood (AR + white noise)");
    for (int i = 0; criteria[i] || gyrf_criterion_name((gyrf_criterion)i); ++i)
        assert_string_equal(gyrf_criterion_name((gyrf_criterion)i), criteria[i]);
    for (int i = 0; detrends[i] || gyrf_detrend_name((gyrf_detrend)i); ++i)
        assert_string_equal(gyrf_detrend_name((gyrf_detrend)i), detrends[i]);
    for (int i = 0; modes[i] || gyrf_outlier_mode_name((gyrf_outlier_mode)i); ++i)
        assert_string_equal(gyrf_outlier_mode_name((gyrf_outlier_mode)i), modes[i]);
    gyrf_outlier_mode o = GYRF_OUTLIERS_FLAG;
    assert_int_equal(gyrf_outlier_mode_from_name("drop", &o), GYRF_E_INVALID_ARG);
    assert_int_equal(o, GYRF_OUTLIERS_FLAG);
    assert_int_equal(gyrf_outlier_mode_from_name(NULL, &o), GYRF_E_INVALID_ARG);
    gyrf_criterion c = GYRF_CRITERION_AIC;
    assert_int_equal(gyrf_criterion_from_name("bic", &c), GYRF_OK);
    assert_int_equal(c, GYRF_CRITERION_BIC);
    gyrf_detrend d = GYRF_DETREND_NONE;
    assert_int_equal(gyrf_detrend_from_name("linear", &d), GYRF_OK);
    assert_int_equal(d, GYRF_DETREND_LINEAR);
    assert_null(gyrf_ar_method_name((gyrf_ar_method)-1));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ar2_conditional_estimators),
        cmocka_unit_test(test_ar4_conditional_estimators),
        cmocka_unit_test(test_adf_interior_p_value),
        cmocka_unit_test(test_order_selection),
        cmocka_unit_test(test_kalman_filter_matches_reference),
        cmocka_unit_test(test_ml_recovers_noisy_ar2),
        cmocka_unit_test(test_state_space),
        cmocka_unit_test(test_roots_closed_form),
        cmocka_unit_test(test_outliers),
        cmocka_unit_test(test_linear_detrend),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_family_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
