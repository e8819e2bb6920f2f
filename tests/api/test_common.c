/* Status codes, error text and version contract of gyrf-common.h. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_status_values_are_pinned),
        cmocka_unit_test(test_strerror_never_null_and_distinct),
        cmocka_unit_test(test_version_agrees),
        cmocka_unit_test(test_lifecycle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
