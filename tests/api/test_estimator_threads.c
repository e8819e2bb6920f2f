/* Handles are independent across threads: four threads filtering with their
 * own handles give bit-identical results to the same work done one after
 * another, and the KF thread's output is statsmodels' filtered state (the
 * fixture test_estimator.c checks sample by sample), so a handle that failed
 * to start, or threads that corrupted each other identically, cannot pass.
 * Run under ThreadSanitizer in CI. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gyrf/gyrf.h>

#include "fixture.h"

#define N_THREADS 4
#define MAX_SAMPLES 8192

static double data[MAX_SAMPLES], zref[MAX_SAMPLES]; /* measurements; statsmodels' filtered state */
static size_t n_samples;

struct job {
    int method;
    double seed;
    gyrf_status status; /* the first status that was not GYRF_OK, else GYRF_OK */
    double out[MAX_SAMPLES];
};

static void *run(void *arg)
{
    struct job *j = arg;
    /* The fixture's model (make_fixtures.py, noisy_fixture): the method
     * paper's AR(2), q = 1, r = 0.5, 10 Hz. */
    const double a[2] = {0.5235, -0.2411}, q = 1.0, r = 0.5;
    gyrf_estimator *g = NULL;
    j->status = gyrf_create(&g, (gyrf_method)j->method, 1, a, 2, &q, &r, 10.0, 0);
    if (j->status != GYRF_OK)
        return NULL;
    if (j->method >= GYRF_METHOD_PF) {
        if ((j->status = gyrf_set_param(g, GYRF_PARAM_PARTICLES, 300)) == GYRF_OK)
            j->status = gyrf_set_param(g, GYRF_PARAM_SEED, j->seed);
    }
    if (j->status == GYRF_OK)
        j->status = gyrf_push_block(g, data, n_samples, j->out);
    gyrf_destroy(g);
    return NULL;
}

static void test_parallel_equals_sequential(void **state)
{
    (void)state;
    size_t n = 0, nref = 0;
    double *y = fixture_column("ar2_noise.csv", 0, &n);
    double *z = fixture_column("ar2_noise_kf.csv", 0, &nref);
    const int read = y && z && n == nref && n > 100 && n <= MAX_SAMPLES;
    if (read) {
        memcpy(data, y, n * sizeof *y);
        memcpy(zref, z, n * sizeof *z);
        n_samples = n;
    }
    free(y); /* before any assertion: a failed one must not leak them */
    free(z);
    assert_true(read);
    static struct job par[N_THREADS], seq[N_THREADS];
    const int methods[N_THREADS] = {GYRF_METHOD_KF, GYRF_METHOD_PF, GYRF_METHOD_RPF, GYRF_METHOD_OPF};
    for (int t = 0; t < N_THREADS; ++t) {
        par[t].method = seq[t].method = methods[t];
        par[t].seed = seq[t].seed = 10 + t;
        par[t].status = seq[t].status = GYRF_E_STATE; /* overwritten by run() */
    }
    pthread_t th[N_THREADS];
    for (int t = 0; t < N_THREADS; ++t)
        assert_int_equal(pthread_create(&th[t], NULL, run, &par[t]), 0);
    for (int t = 0; t < N_THREADS; ++t)
        assert_int_equal(pthread_join(th[t], NULL), 0);
    for (int t = 0; t < N_THREADS; ++t)
        run(&seq[t]);
    for (int t = 0; t < N_THREADS; ++t) {
        assert_int_equal(par[t].status, GYRF_OK);
        assert_int_equal(seq[t].status, GYRF_OK);
        assert_memory_equal(par[t].out, seq[t].out, n * sizeof par[t].out[0]);
    }
    /* The KF thread against statsmodels; the particle filters within a
     * loose band of it (300 particles: their RMS distance to the exact
     * filter's mean is a fraction of the state's own spread). */
    double worst = 0.0;
    for (size_t k = 0; k < n; ++k)
        worst = fmax(worst, fabs(par[0].out[k] - zref[k]));
    printf("# KF thread vs statsmodels: max |dz| %.2e over %zu samples\n", worst, n);
    assert_true(worst < 1e-10);
    for (int t = 1; t < N_THREADS; ++t) {
        double d2 = 0.0, z2 = 0.0;
        for (size_t k = 0; k < n; ++k) {
            d2 += (par[t].out[k] - zref[k]) * (par[t].out[k] - zref[k]);
            z2 += zref[k] * zref[k];
        }
        printf("# method %d: RMS distance to the exact filter %.3f of its RMS %.3f\n", methods[t], sqrt(d2 / (double)n),
               sqrt(z2 / (double)n));
        assert_true(sqrt(d2 / (double)n) < 0.25 * sqrt(z2 / (double)n));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parallel_equals_sequential),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
