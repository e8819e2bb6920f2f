/* Status codes, error text and version contract of gyrf-common.h. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gyrf/gyrf.h>

static void test_status_values_are_pinned(void **state)
{
    (void)state;
    /* The ABI promises these numbers; a change here breaks every caller. */
    assert_int_equal(GYRF_OK, 0);
    assert_int_equal(GYRF_E_INVALID_ARG, 1);
    assert_int_equal(GYRF_E_NO_MEMORY, 2);
    assert_int_equal(GYRF_E_NOT_ENOUGH_DATA, 3);
    assert_int_equal(GYRF_E_BAD_DATA, 4);
    assert_int_equal(GYRF_E_NUMERICAL, 5);
    assert_int_equal(GYRF_E_IO, 6);
    assert_int_equal(GYRF_E_UNSUPPORTED, 7);
    assert_int_equal(GYRF_E_STATE, 8);
    assert_int_equal(GYRF_E_INTERNAL, 9);
}

static void test_strerror_never_null_and_distinct(void **state)
{
    (void)state;
    const char *texts[10];
    for (int s = 0; s <= 9; ++s) {
        texts[s] = gyrf_strerror((gyrf_status)s);
        assert_non_null(texts[s]);
        assert_true(strlen(texts[s]) > 0);
        for (int t = 0; t < s; ++t)
            assert_string_not_equal(texts[s], texts[t]);
    }
    assert_string_equal(gyrf_strerror(GYRF_OK), "success");
    const char *unknown = gyrf_strerror((gyrf_status)12345);
    assert_non_null(unknown);
    assert_string_equal(unknown, "unknown status code");
    assert_non_null(gyrf_strerror((gyrf_status)-1));
}

static void test_version_agrees(void **state)
{
    (void)state;
    char expected[64];
    snprintf(expected, sizeof expected, "%d.%d.%d", GYRF_VERSION_MAJOR, GYRF_VERSION_MINOR,
             GYRF_VERSION_PATCH);
    assert_string_equal(gyrf_version_string(), expected);
    assert_string_equal(gyrf_version_string(), GYRF_VERSION_STRING);
    assert_int_equal(gyrf_version_number(), GYRF_VERSION_NUMBER);
    assert_int_equal(gyrf_version_number(),
                     (uint32_t)(GYRF_VERSION_MAJOR * 10000 + GYRF_VERSION_MINOR * 100 + GYRF_VERSION_PATCH));
}

static void test_lifecycle(void **state)
{
    (void)state;
    gyrf_ar_destroy(NULL); /* no-op */
    assert_int_equal(gyrf_ar_create(NULL), GYRF_E_INVALID_ARG);
    gyrf_ar *ar = NULL;
    assert_int_equal(gyrf_ar_create(&ar), GYRF_OK);
    assert_non_null(ar);
    assert_string_equal(gyrf_ar_last_error(ar), "");
    assert_non_null(gyrf_ar_last_error(NULL));
    double v = 0;
    /* No result yet: a state error with a message. */
    assert_int_equal(gyrf_ar_get(ar, GYRF_AR_ORDER, &v), GYRF_E_STATE);
    assert_true(strlen(gyrf_ar_last_error(ar)) > 0);
    gyrf_ar_destroy(ar);
}

/* gyrf_normals against splitmix64's published test vector (seed 1234567:
 * 6457827717110365317, 3203168211198807973, 9817491932198370423,
 * 4593380528125082431; Vigna's splitmix64.c) turned into Box-Muller normals
 * by hand: u = ((z >> 11) + 0.5) 2^-53, sqrt(-2 ln u1) cos(2 pi u2). */
static double u_of(uint64_t z) { return ((double)(z >> 11) + 0.5) * 0x1.0p-53; }

static void test_normals_stream(void **state)
{
    (void)state;
    const uint64_t z[4] = {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                           4593380528125082431ull};
    uint64_t s = 1234567;
    double x[2];
    assert_int_equal(gyrf_normals(&s, x, 2), GYRF_OK);
    for (int i = 0; i < 2; ++i) {
        const double want = sqrt(-2.0 * log(u_of(z[2 * i]))) * cos(6.283185307179586 * u_of(z[2 * i + 1]));
        print_message("# normal %d: %.17g (by hand %.17g)\n", i, x[i], want);
        assert_true(fabs(x[i] - want) <= 4e-16 * fabs(want) + 1e-300);
    }
    assert_true(s == 1234567ull + 4ull * 0x9e3779b97f4a7c15ull);
    /* Calls in a row continue one stream. */
    uint64_t a = 99, b = 99;
    double whole[6], part[6];
    gyrf_normals(&a, whole, 6);
    gyrf_normals(&b, part, 2);
    gyrf_normals(&b, part + 2, 4);
    assert_memory_equal(whole, part, sizeof whole);
    assert_int_equal(gyrf_normals(NULL, x, 1), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_normals(&s, NULL, 1), GYRF_E_INVALID_ARG);
    assert_int_equal(gyrf_normals(&s, NULL, 0), GYRF_OK);
}

/* gyrf_stamp_quality_json: every field under its key, the two-call idiom. */
static void test_stamp_quality_json(void **state)
{
    (void)state;
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    q.rate_hz = 100.5;
    q.gaps = 3;
    q.missing = 17;
    q.largest_gap = 9;
    q.late = 2;
    q.stalls = 1;
    q.stall_periods = 4;
    q.jitter_rms = 0.25;
    q.jitter_max_s = 0.0015;
    q.longest_step_s = 0.09;
    q.longest_stall_s = 0.05;
    q.bursts = 1;
    size_t length = 0;
    assert_int_equal(gyrf_stamp_quality_json(&q, NULL, 0, &length), GYRF_OK);
    char text[512];
    assert_true(length < sizeof text);
    memset(text, 'x', sizeof text);
    assert_int_equal(gyrf_stamp_quality_json(&q, text, length, &length), GYRF_OK); /* too small: untouched */
    assert_true(text[0] == 'x');
    assert_int_equal(gyrf_stamp_quality_json(&q, text, sizeof text, &length), GYRF_OK);
    print_message("# %s\n", text);
    assert_int_equal(strlen(text), length);
    assert_string_equal(text, "{\"gaps\":3,\"host_bursts\":true,\"jitter_max_s\":0.0015,\"jitter_rms_periods\":0.25,"
                              "\"largest_gap_samples\":9,\"late_stamps\":2,\"longest_stall_s\":0.05,\"longest_step_s\":0.09,"
                              "\"missing_samples\":17,\"rate_hz\":100.5,\"sequence_counter\":false,\"stall_periods\":4,"
                              "\"stalls\":1}");
    q.struct_size = 8;
    assert_int_equal(gyrf_stamp_quality_json(&q, text, sizeof text, &length), GYRF_E_INVALID_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_status_values_are_pinned),
        cmocka_unit_test(test_strerror_never_null_and_distinct),
        cmocka_unit_test(test_version_agrees),
        cmocka_unit_test(test_lifecycle),
        cmocka_unit_test(test_normals_stream),
        cmocka_unit_test(test_stamp_quality_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
