/* Handles are independent across threads: four threads filtering with their
 * own handles give bit-identical results to the same work done one after
 * another. Run under ThreadSanitizer in CI. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <gyrf/gyrf.h>

#define N_SAMPLES 2000
#define N_THREADS 4

static double data[N_SAMPLES];

struct job {
    int method;
    double seed;
    double out[N_SAMPLES];
};

static void *run(void *arg)
{
    struct job *j = arg;
    const double a[2] = {0.5235, -0.2411}, q = 45.0, r = 0.3;
    gyrf_estimator *g = NULL;
    if (gyrf_create(&g, (gyrf_method)j->method, 1, a, 2, &q, &r, 10.0, 0) != GYRF_OK)
        return NULL;
    if (j->method >= GYRF_METHOD_PF) {
        gyrf_set_param(g, GYRF_PARAM_PARTICLES, 300);
        gyrf_set_param(g, GYRF_PARAM_SEED, j->seed);
    }
    gyrf_push_block(g, data, N_SAMPLES, j->out);
    gyrf_destroy(g);
    return NULL;
}

static void test_parallel_equals_sequential(void **state)
{
    (void)state;
    for (int i = 0; i < N_SAMPLES; ++i)
        data[i] = 3.0 * sin(0.01 * i) + cos(0.37 * i);
    static struct job par[N_THREADS], seq[N_THREADS];
    const int methods[N_THREADS] = {GYRF_METHOD_KF, GYRF_METHOD_PF, GYRF_METHOD_RPF, GYRF_METHOD_OPF};
    for (int t = 0; t < N_THREADS; ++t) {
        par[t].method = seq[t].method = methods[t];
        par[t].seed = seq[t].seed = 10 + t;
    }
    pthread_t th[N_THREADS];
    for (int t = 0; t < N_THREADS; ++t)
        assert_int_equal(pthread_create(&th[t], NULL, run, &par[t]), 0);
    for (int t = 0; t < N_THREADS; ++t)
        pthread_join(th[t], NULL);
    for (int t = 0; t < N_THREADS; ++t)
        run(&seq[t]);
    for (int t = 0; t < N_THREADS; ++t)
        assert_memory_equal(par[t].out, seq[t].out, sizeof par[t].out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parallel_equals_sequential),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
