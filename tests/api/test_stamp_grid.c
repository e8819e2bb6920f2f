/* gyrf_stamp_grid_fit through the C API on the stamp patterns real IMU
 * drivers and hosts produce, each simulated with a known truth (the sample
 * times, the samples lost, the stalls): the rate within 0.05 % of the truth,
 * the missing samples within 1 % (exactly, where a sequence counter gives
 * them), no stall or late stamp counted as a gap. Each class prints its
 * figures (docs/bags.md, "Time stamps", tabulates them). */
#include <gyrf/gyrf.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

/* xorshift64*: a fixed stream per class, so every run sees the same stamps. */
static uint64_t rng_state;
static void seed(uint64_t s) { rng_state = s * 0x9E3779B97F4A7C15ull + 1; }
static double uniform(void) /* [0, 1) */
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 0x2545F4914F6CDD1Dull) >> 11) * 0x1.0p-53;
}

#define MAX_N 40000
static int64_t t_ns[MAX_N];
static uint64_t seq[MAX_N];

/* One class: the fit, printed, against its truth. */
static gyrf_stamp_quality fit(const char *name, size_t n, int with_seq, double true_rate, uint64_t true_missing)
{
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    const gyrf_status st = gyrf_stamp_grid_fit(t_ns, with_seq ? seq : NULL, n, &q, NULL, 0, NULL);
    if (st != GYRF_OK)
        printf("# %s: %s (stamp %llu)\n", name, gyrf_stamp_grid_error(), (unsigned long long)q.fault_index);
    assert_int_equal(st, GYRF_OK);
    printf("# %-28s n %5zu: rate %.6f Hz (truth %.6f, %+.4f %%), gaps %llu, missing %llu (truth %llu), stalls %llu, "
           "late %llu, jitter %.3f periods rms, longest step %.3f s%s\n",
           name, n, q.rate_hz, true_rate, 100.0 * (q.rate_hz / true_rate - 1.0), (unsigned long long)q.gaps,
           (unsigned long long)q.missing, (unsigned long long)true_missing, (unsigned long long)q.stalls,
           (unsigned long long)q.late, q.jitter_rms, q.longest_step_s, q.bursts ? ", bursts" : "");
    assert_true(fabs(q.rate_hz / true_rate - 1.0) < 5e-4);
    assert_true(fabs((double)q.missing - (double)true_missing) <= 0.01 * (double)true_missing);
    return q;
}

static int64_t ns(double s) { return (int64_t)llround(s * 1e9); }

/* Driver stamps with step jitter up to +-30 % of the period. */
static void test_jitter(void **state)
{
    (void)state;
    seed(1);
    const double T = 0.01;
    const size_t n = 20000;
    for (size_t k = 0; k < n; ++k)
        t_ns[k] = ns(1.7e9 + T * (double)k + 0.15 * T * (2.0 * uniform() - 1.0)); /* steps within +-30 % */
    gyrf_stamp_quality q = fit("jitter +-30 % steps", n, 0, 100.0, 0);
    assert_int_equal(q.gaps, 0);
}

/* Late stamps that the next ones catch up: 5 % of stamps late by 0.3-0.9
 * periods, and 2 % of runs of three bunched at the third's time. */
static void test_late(void **state)
{
    (void)state;
    seed(2);
    const double T = 0.004;
    const size_t n = 20000;
    for (size_t k = 0; k < n; ++k)
        t_ns[k] = ns(T * (double)k + (uniform() < 0.05 ? T * (0.3 + 0.6 * uniform()) : 0.0));
    for (size_t k = 10; k + 3 < n; k += 50)
        if (uniform() < 0.5)
            for (size_t i = 0; i < 3; ++i)
                t_ns[k + i] = ns(T * (double)(k + 2) + 1e-5 * (double)i);
    gyrf_stamp_quality q = fit("late stamps caught up", n, 0, 250.0, 0);
    assert_int_equal(q.gaps, 0);
    assert_true(q.late > 1000);
}

/* A clock 200 ppm fast, with +-10 % jitter. */
static void test_drift(void **state)
{
    (void)state;
    seed(3);
    const double T = 0.005 * (1.0 + 2e-4);
    const size_t n = 40000;
    for (size_t k = 0; k < n; ++k)
        t_ns[k] = ns(T * (double)k + 0.1 * T * (2.0 * uniform() - 1.0));
    gyrf_stamp_quality q = fit("clock drift 200 ppm", n, 0, 1.0 / T, 0);
    assert_int_equal(q.gaps, 0);
}

/* Stalls of up to a second where no sample was taken, header.seq contiguous
 * (the drone pattern: 50 Hz, 84 stalls, the longest 1.0 s). */
static size_t make_stalls(uint64_t *stall_periods)
{
    seed(4);
    const double T = 0.02;
    size_t n = 4308;
    double g = 0.0;
    *stall_periods = 0;
    for (size_t k = 0; k < n; ++k) {
        if (k > 0 && k % 51 == 0 && k / 51 <= 84) {
            const uint64_t s = k / 51 == 42 ? 49 : 1 + (uint64_t)(uniform() * 10.0);
            g += T * (double)s;
            *stall_periods += s;
        }
        t_ns[k] = ns(1000.0 + g + 0.1 * T * (2.0 * uniform() - 1.0));
        seq[k] = 7 + k;
        g += T;
    }
    return n;
}

static void test_stalls_with_seq(void **state)
{
    (void)state;
    uint64_t periods = 0;
    const size_t n = make_stalls(&periods);
    gyrf_stamp_quality q = fit("stalls, seq contiguous", n, 1, 50.0, 0);
    assert_int_equal(q.gaps, 0);
    assert_int_equal(q.stalls, 84);
    assert_int_equal(q.stall_periods, periods);
    assert_true(fabs(q.longest_stall_s - 1.0) < 0.01);
}

/* The same stamps without a counter: every stall is a gap. */
static void test_stalls_without_seq(void **state)
{
    (void)state;
    uint64_t periods = 0;
    const size_t n = make_stalls(&periods);
    gyrf_stamp_quality q = fit("stalls, no seq", n, 0, 50.0, periods);
    assert_int_equal(q.gaps, 84);
}

/* Samples lost in transport: seq jumps, gaps of exactly that many samples. */
static void test_lost(void **state)
{
    (void)state;
    seed(5);
    const double T = 0.01;
    size_t n = 20000;
    uint64_t s = 0, lost = 0;
    for (size_t k = 0; k < n; ++k) {
        if (k > 0 && k % 500 == 0) {
            const uint64_t j = 1 + (uint64_t)(uniform() * 20.0);
            s += j;
            lost += j;
        }
        t_ns[k] = ns(T * (double)s + 0.2 * T * (2.0 * uniform() - 1.0));
        seq[k] = s;
        ++s;
    }
    gyrf_stamp_quality q = fit("lost in transport, seq", n, 1, 100.0, lost);
    assert_int_equal(q.missing, lost);
    assert_int_equal(q.gaps, 39);
    assert_int_equal(q.stalls, 0);
    q = fit("lost in transport, no seq", n, 0, 100.0, lost);
    assert_int_equal(q.gaps, 39);
}

/* Host stamps of buffered bursts: a 100 Hz sensor read 10 samples at a time
 * every 100 ms with 0-5 ms latency, 0.2 ms apart in a burst; with a hole of
 * 20 samples, and with driver jitter under the bursts. */
static void test_bursts(void **state)
{
    (void)state;
    seed(6);
    const double T = 0.01;
    const size_t n = 20000;
    for (int pass = 0; pass < 3; ++pass) {
        uint64_t hole = pass == 1 ? 20 : 0;
        size_t k = 0;
        uint64_t idx = 0;
        while (k < n) {
            if (pass == 1 && k == 10000)
                idx += hole;
            const double arrival = T * (double)(idx + 9) + 0.005 * uniform() + (pass == 2 ? 0.004 * uniform() : 0.0);
            for (size_t i = 0; i < 10 && k < n; ++i, ++k, ++idx)
                t_ns[k] = ns(arrival + 2e-4 * (double)i);
        }
        gyrf_stamp_quality q = fit(pass == 0 ? "host bursts" : pass == 1 ? "host bursts, 20 lost" : "host bursts + jitter", n,
                                   0, 100.0, hole);
        assert_int_equal(q.bursts, 1);
        assert_int_equal(q.gaps, pass == 1 ? 1 : 0);
    }
}

/* The two real driver patterns of docs/bags.md: a 50 Hz drone IMU (bz2 ROS 1
 * bag, 4,308 messages over 92.4 s, 84 steps over 40 ms, the longest 1.0 s,
 * seq contiguous) and a 250 Hz USB IMU (13,964 messages over 56.24 s, steps
 * 0.7-10.9 ms, about 75 near 8 ms): the rate within 0.3 % of 1 / median
 * step. */
static int compare_doubles(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_step(size_t n)
{
    static double steps[MAX_N];
    for (size_t k = 1; k < n; ++k)
        steps[k - 1] = (double)(t_ns[k] - t_ns[k - 1]) * 1e-9;
    qsort(steps, n - 1, sizeof steps[0], compare_doubles);
    return steps[(n - 1) / 2];
}

static void test_usb_250hz(void **state)
{
    (void)state;
    seed(7);
    const double T = 0.004;
    const size_t n = 13964;
    uint64_t idx = 0, missing = 0;
    for (size_t k = 0; k < n; ++k) {
        if (k > 0 && k % 186 == 0) { /* about 75 single samples missing: an 8 ms step */
            ++idx;
            ++missing;
        }
        double late = uniform() < 0.02 ? T * 0.6 * uniform() : 0.0; /* a late stamp, the next catches up */
        t_ns[k] = ns(T * (double)idx + 0.05 * T * uniform() + late);
        ++idx;
    }
    const double med = median_step(n);
    gyrf_stamp_quality q = fit("USB 250 Hz pattern", n, 0, 250.0, missing);
    assert_true(fabs(q.rate_hz * med - 1.0) < 3e-3);
}

static void test_drone_50hz(void **state)
{
    (void)state;
    uint64_t periods = 0;
    const size_t n = make_stalls(&periods);
    const double med = median_step(n);
    gyrf_stamp_quality q = fit("drone 50 Hz pattern, seq", n, 1, 50.0, 0);
    assert_true(fabs(q.rate_hz * med - 1.0) < 3e-3);
}

/* A rate change mid-record, and stamps going back: errors naming the stamp. */
static void test_errors(void **state)
{
    (void)state;
    const size_t n = 4000;
    for (size_t k = 0; k < n; ++k)
        t_ns[k] = k < 2000 ? ns(0.01 * (double)k) : ns(20.0 + 0.005 * (double)(k - 2000));
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    assert_int_equal(gyrf_stamp_grid_fit(t_ns, NULL, n, &q, NULL, 0, NULL), GYRF_E_BAD_DATA);
    printf("# rate change at stamp 2000: \"%s\" at stamp %llu\n", gyrf_stamp_grid_error(),
           (unsigned long long)q.fault_index);
    assert_true(q.fault_index >= 1997 && q.fault_index <= 2003);
    assert_non_null(strstr(gyrf_stamp_grid_error(), "rate changes"));
    for (size_t k = 0; k < n; ++k)
        t_ns[k] = ns(0.01 * (double)k);
    t_ns[777] = t_ns[775];
    assert_int_equal(gyrf_stamp_grid_fit(t_ns, NULL, n, &q, NULL, 0, NULL), GYRF_E_BAD_DATA);
    assert_int_equal(q.fault_index, 777);
    assert_non_null(strstr(gyrf_stamp_grid_error(), "go back"));
    /* Any two int64 stamps: no overflow (INT64_MIN to INT64_MAX spans 2^64 ns). */
    t_ns[0] = INT64_MIN;
    t_ns[1] = INT64_MAX;
    assert_int_equal(gyrf_stamp_grid_fit(t_ns, NULL, 2, &q, NULL, 0, NULL), GYRF_OK);
    assert_true(fabs(q.rate_hz * 18446744073.709551615 - 1.0) < 1e-12);
    assert_int_equal(gyrf_stamp_grid_fit(t_ns, NULL, 1, &q, NULL, 0, NULL), GYRF_E_NOT_ENOUGH_DATA);
    q.struct_size = 8;
    assert_int_equal(gyrf_stamp_grid_fit(t_ns, NULL, 2, &q, NULL, 0, NULL), GYRF_E_INVALID_ARG);
}

/* The holes listed (two-call idiom) where the truth put them. */
static void test_holes(void **state)
{
    (void)state;
    const size_t n = 1000;
    uint64_t idx = 0;
    for (size_t k = 0; k < n; ++k) {
        if (k == 300)
            idx += 5;
        if (k == 700)
            idx += 2;
        t_ns[k] = ns(0.01 * (double)idx++);
        seq[k] = k == 700 ? seq[k - 1] + 3 : k ? seq[k - 1] + 1 : 0; /* 700: 2 lost; 300: a stall */
    }
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    size_t count = 0;
    assert_int_equal(gyrf_stamp_grid_fit(t_ns, seq, n, &q, NULL, 0, &count), GYRF_OK);
    assert_int_equal(count, 2);
    gyrf_stamp_hole holes[2];
    assert_int_equal(gyrf_stamp_grid_fit(t_ns, seq, n, &q, holes, 2, &count), GYRF_OK);
    assert_int_equal(holes[0].index, 300);
    assert_int_equal(holes[0].periods, 5);
    assert_int_equal(holes[0].lost, 0);
    assert_int_equal(holes[1].index, 700);
    assert_int_equal(holes[1].periods, 2);
    assert_int_equal(holes[1].lost, 2);
    assert_int_equal(q.gaps, 1);
    assert_int_equal(q.missing, 2);
    assert_int_equal(q.stalls, 1);
    assert_int_equal(q.largest_gap_index, 700);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jitter),          cmocka_unit_test(test_late),
        cmocka_unit_test(test_drift),           cmocka_unit_test(test_stalls_with_seq),
        cmocka_unit_test(test_stalls_without_seq), cmocka_unit_test(test_lost),
        cmocka_unit_test(test_bursts),          cmocka_unit_test(test_usb_250hz),
        cmocka_unit_test(test_drone_50hz),      cmocka_unit_test(test_errors),
        cmocka_unit_test(test_holes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
