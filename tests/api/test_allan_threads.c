/* The averaging factors of one Allan analysis spread over worker threads
 * (past about 1e7 terms) give each deviation bit for bit as an analysis of
 * that factor alone (one factor: no threads), for every statistic the
 * analysis threads. In the `threads` suite, so ThreadSanitizer runs it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gyrf/gyrf.h>

#include "testrng.h"

enum { n = 1000000, max_taus = 64 };

static size_t octave_devs(const double *y, gyrf_allan_stat stat, double *af, double *dev)
{
    gyrf_allan *a = NULL;
    size_t k = 0, k2 = 0;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_STAT, stat), GYRF_OK);
    assert_int_equal(gyrf_allan_compute(a, y, n, 1.0), GYRF_OK);
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_AF, af, max_taus, &k), GYRF_OK);
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_DEV, dev, max_taus, &k2), GYRF_OK);
    assert_int_equal(k, k2);
    gyrf_allan_destroy(a);
    return k;
}

static double one_factor(const double *y, gyrf_allan_stat stat, double m)
{
    gyrf_allan *a = NULL;
    double dev = 0.0;
    size_t k = 0;
    assert_int_equal(gyrf_allan_create(&a), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_STAT, stat), GYRF_OK);
    assert_int_equal(gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_EXPLICIT), GYRF_OK);
    assert_int_equal(gyrf_allan_set_taus(a, &m, 1), GYRF_OK);
    assert_int_equal(gyrf_allan_compute(a, y, n, 1.0), GYRF_OK);
    assert_int_equal(gyrf_allan_get_array(a, GYRF_ALLAN_DEV, &dev, 1, &k), GYRF_OK);
    assert_int_equal(k, 1);
    gyrf_allan_destroy(a);
    return dev;
}

static void test_threaded_factors_equal_single_factors(void **state)
{
    (void)state;
    double *y = malloc(n * sizeof *y);
    assert_non_null(y);
    rng_state = 21u;
    for (size_t i = 0; i < n; ++i)
        y[i] = gauss() + 0.1;
    const gyrf_allan_stat stats[] = {GYRF_ALLAN_OADEV, GYRF_ALLAN_MDEV, GYRF_ALLAN_HDEV, GYRF_ALLAN_TOTDEV};
    const char *names[] = {"oadev", "mdev", "hdev", "totdev"};
    for (size_t s = 0; s < 4; ++s) {
        double af[max_taus], dev[max_taus];
        const size_t k = octave_devs(y, stats[s], af, dev);
        assert_true(k >= 15); /* about 1.5e7 terms or more: past the threading threshold */
        size_t same = 0;
        for (size_t i = 0; i < k; ++i)
            same += memcmp(&dev[i], &(double){one_factor(y, stats[s], af[i])}, sizeof(double)) == 0;
        printf("# %s: %zu of %zu octave deviations bit-identical to the factor alone\n", names[s], same, k);
        assert_int_equal(same, k);
    }
    free(y);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_threaded_factors_equal_single_factors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
