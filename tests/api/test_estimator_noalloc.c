/* The per-sample path allocates nothing: malloc, calloc and realloc are
 * interposed and counted while samples are pushed and estimates read, for
 * every method (glibc's __libc_* entry points do the real work). Not built
 * under sanitizers, which interpose malloc themselves. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gyrf/gyrf.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);

static volatile int counting = 0;
static volatile long allocations = 0;

void *malloc(size_t n)
{
    if (counting)
        ++allocations;
    return __libc_malloc(n);
}
void *calloc(size_t a, size_t b)
{
    if (counting)
        ++allocations;
    return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n)
{
    if (counting)
        ++allocations;
    return __libc_realloc(p, n);
}
void free(void *p) { __libc_free(p); }

static void test_no_allocation_per_sample(void **state)
{
    (void)state;
    /* Control: the counter does see the library's allocations (creating a handle allocates). */
    {
        const double a1 = 0.5, q1 = 1, r1 = 1;
        gyrf_estimator *c = NULL;
        allocations = 0;
        counting = 1;
        assert_int_equal(gyrf_create(&c, GYRF_METHOD_PF, 1, &a1, 1, &q1, &r1, 10.0, 0), GYRF_OK);
        counting = 0;
        assert_true(allocations > 0);
        gyrf_destroy(c);
    }
    const double a[3] = {0.5235, -0.2411, 0.05}, q[3] = {45, 1, 2}, r[3] = {0.3, 1, 0.5};
    const double coef[9] = {a[0], a[1], a[2], 0.9, 0, 0, 0.2, 0.1, 0};
    /* The general state-space form too (gyrf_create_state_space): a random
     * walk plus a Gauss-Markov state per axis, from gyrf_model_from_noise. */
    const double terms[5] = {1e-4, 0.01, 0.004, 2e-4, 0};
    gyrf_noise_model nm;
    nm.struct_size = sizeof nm;
    assert_int_equal(gyrf_model_from_noise(terms, 30.0, NAN, 100.0, &nm), GYRF_OK);
    double F[12], Q[12], P0[12], rv[3];
    for (int a = 0; a < 3; ++a) {
        memcpy(F + 4 * a, nm.F, sizeof nm.F);
        memcpy(Q + 4 * a, nm.Q, sizeof nm.Q);
        memcpy(P0 + 4 * a, nm.P0, sizeof nm.P0);
        rv[a] = nm.var_v;
    }
    for (int m = 0; m <= 9; ++m) {
        gyrf_estimator *g = NULL;
        if (m <= 4)
            assert_int_equal(gyrf_create(&g, (gyrf_method)m, 3, coef, 3, q, r, 100.0, 0), GYRF_OK);
        else
            assert_int_equal(gyrf_create_state_space(&g, (gyrf_method)(m - 5), 3, 2, F, Q, P0, rv, 100.0), GYRF_OK);
        if (m % 5 >= GYRF_METHOD_PF) {
            assert_int_equal(gyrf_set_param(g, GYRF_PARAM_PARTICLES, 500), GYRF_OK);
            assert_int_equal(gyrf_set_param(g, GYRF_PARAM_ESS_THRESHOLD, 1.0), GYRF_OK); /* resample every step */
        }
        double y[3], block[300], out[300];
        for (int i = 0; i < 300; ++i)
            block[i] = sin(0.1 * i);
        gyrf_state s;
        s.struct_size = sizeof s;
        allocations = 0;
        counting = 1;
        for (int k = 0; k < 200; ++k) {
            y[0] = sin(0.05 * k);
            y[1] = cos(0.03 * k);
            y[2] = 0.1 * k;
            /* every 50th sample after a gap of 3 periods: the dropout path too */
            const double t = 0.01 * k + (k >= 100 ? 0.03 : 0.0);
            if (gyrf_push_sample(g, t, y) != GYRF_OK)
                break;
            gyrf_estimate(g, 1, &s);
        }
        gyrf_push_block(g, block, 100, out);
        counting = 0;
        printf("# %s%s: %ld allocations in 300 samples\n", gyrf_method_name((gyrf_method)(m % 5)),
               m >= 5 ? " (state space)" : "", allocations);
        assert_int_equal(allocations, 0);
        assert_true(s.samples == 200 && s.gap_steps == 3);
        gyrf_destroy(g);
    }
}

/* The health monitor's push (gyrf-monitor.h): window ends, verdicts, events
 * and faults included, over 2 h of a two-axis stream with a stuck stretch. */
static void test_monitor_push_allocates_nothing(void **state)
{
    (void)state;
    gyrf_monitor_config c;
    memset(&c, 0, sizeof c);
    c.struct_size = sizeof c;
    c.rate_hz = 100.0;
    gyrf_monitor_axis a[2];
    memset(a, 0, sizeof a);
    for (int i = 0; i < 2; ++i) {
        a[i].struct_size = sizeof a[i];
        a[i].noise_density = 1e-3;
        a[i].bias_instability = 2e-4;
        a[i].random_walk = 1e-4;
        a[i].full_scale = 1.0;
    }
    gyrf_monitor *m = NULL;
    assert_int_equal(gyrf_monitor_create(&m, &c, a, 2), GYRF_OK);
    uint64_t x = 12345;
    gyrf_monitor_event ev[8];
    size_t count = 0;
    gyrf_monitor_axis_report r;
    memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    allocations = 0;
    counting = 1;
    for (long i = 0; i < 720000; ++i) {
        double v[2];
        for (int k = 0; k < 2; ++k) {
            x = x * 6364136223846793005ull + 1442695040888963407ull;
            v[k] = ((double)(x >> 11) * 0x1.0p-53 - 0.5) * 0.03; /* sd 0.0087: about N sqrt(rate) */
        }
        if (i >= 360000 && i < 360200)
            v[0] = 0.25; /* stuck, then a step back */
        if (i == 500000)
            v[1] = 1.5; /* past the full scale */
        gyrf_monitor_push(m, i * 10000000LL, v);
        if (i % 100 == 99) {
            gyrf_monitor_take_events(m, ev, 8, &count, NULL);
            gyrf_monitor_report(m, 0, &r);
        }
    }
    counting = 0;
    unsigned faults = 0;
    int worst = 0;
    gyrf_monitor_worst(m, &worst, &faults);
    assert_true(faults & GYRF_MONITOR_STUCK);
    assert_true(faults & GYRF_MONITOR_SATURATED);
    assert_int_equal(allocations, 0);
    gyrf_monitor_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_allocation_per_sample),
        cmocka_unit_test(test_monitor_push_allocates_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
