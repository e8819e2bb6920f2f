/* gyrf_source_* through the C API: serial protocols over a pseudo-terminal
 * pair fed by a writer thread (with corrupted frames and line noise), and the
 * clear errors of bad sources. The IIO transport is tested in
 * tests/unit/test_iio_device.cpp (fake sysfs + FIFO) and here for its errors. */
#include <gyrf/gyrf.h>

#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <pty.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

struct feed {
    int fd;
    const unsigned char *bytes;
    size_t n;
};

static void *writer(void *arg)
{
    const struct feed *f = arg;
    for (size_t off = 0; off < f->n; off += 13) { /* odd-sized chunks */
        const size_t len = f->n - off < 13 ? f->n - off : 13;
        if (write(f->fd, f->bytes + off, len) < 0)
            break;
        usleep(200);
    }
    return NULL;
}

static size_t wit_frame(unsigned char *out, unsigned char type, const short v[4])
{
    out[0] = 0x55;
    out[1] = type;
    for (int k = 0; k < 4; ++k) {
        out[2 + 2 * k] = (unsigned char)((unsigned short)v[k] & 0xff);
        out[3 + 2 * k] = (unsigned char)((unsigned short)v[k] >> 8);
    }
    unsigned sum = 0;
    for (int k = 0; k < 10; ++k)
        sum += out[k];
    out[10] = (unsigned char)(sum & 0xff);
    return 11;
}

/* Opens uri on the slave of a fresh pty, feeds bytes from a thread, reads
 * until want samples or 2 s; returns the count; rates into rate[]. */
static size_t read_over_pty_axes(const char *query, const unsigned char *bytes, size_t n, size_t want, double *rate,
                                 size_t axes, gyrf_source **keep)
{
    int master, slave;
    char name[128];
    assert_int_equal(openpty(&master, &slave, name, NULL, NULL), 0);
    char uri[256];
    snprintf(uri, sizeof uri, "serial:%s?%s", name, query);
    gyrf_source *s = NULL;
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_OK);
    struct feed f = {master, bytes, n};
    pthread_t th;
    pthread_create(&th, NULL, writer, &f);
    size_t got = 0;
    double t[64];
    for (int tries = 0; tries < 200 && got < want; ++tries) {
        size_t c = 0;
        assert_int_equal(gyrf_source_read(s, t, rate + axes * got, 5, &c, 10), GYRF_OK); /* small capacity: nothing lost */
        got += c;
    }
    pthread_join(th, NULL);
    close(slave);
    close(master);
    *keep = s;
    return got;
}

static size_t read_over_pty(const char *query, const unsigned char *bytes, size_t n, size_t want, double *rate,
                            gyrf_source **keep)
{
    return read_over_pty_axes(query, bytes, n, want, rate, 3, keep);
}

/* accel=1: six channels, the 0x51 acceleration (value / 32768 x 16 g, g =
 * 9.80665 m/s^2, WT901 manual) beside each 0x52 rate frame. */
static void test_witmotion_accel_over_pty(void **state)
{
    (void)state;
    unsigned char bytes[512];
    size_t n = 0;
    for (int k = 0; k < 8; ++k) {
        const short a[4] = {(short)(100 * k), (short)(-2048), (short)(2048 + k), 0};
        const short g[4] = {(short)(1000 * k), 0, (short)(-k), 2500};
        n += wit_frame(bytes + n, 0x51, a);
        n += wit_frame(bytes + n, 0x52, g);
    }
    double v[64 * 6];
    gyrf_source *s = NULL;
    const size_t got = read_over_pty_axes("proto=witmotion&accel=1", bytes, n, 8, v, 6, &s);
    assert_int_equal(got, 8);
    size_t axes = 0;
    assert_int_equal(gyrf_source_info(s, &axes, NULL, NULL), GYRF_OK);
    assert_int_equal(axes, 6);
    const char *name = NULL, *unit = NULL;
    assert_int_equal(gyrf_source_channel(s, 2, &name, &unit), GYRF_OK);
    assert_string_equal(name, "gyro_z");
    assert_string_equal(unit, "deg/s");
    assert_int_equal(gyrf_source_channel(s, 3, &name, &unit), GYRF_OK);
    assert_string_equal(name, "accel_x");
    assert_string_equal(unit, "m/s^2");
    for (size_t k = 0; k < got; ++k) {
        assert_true(v[6 * k] == 1000.0 * (double)k / 32768.0 * 2000.0);
        assert_true(v[6 * k + 3] == 100.0 * (double)k / 32768.0 * 16.0 * 9.80665);
        assert_true(v[6 * k + 4] == -2048.0 / 32768.0 * 16.0 * 9.80665);
        assert_true(v[6 * k + 5] == (2048.0 + (double)k) / 32768.0 * 16.0 * 9.80665);
    }
    gyrf_source_close(s);
}

static void test_witmotion_over_pty(void **state)
{
    (void)state;
    unsigned char bytes[256];
    size_t n = 0;
    const unsigned char noise[5] = {0x00, 0xff, 0x55, 0x13, 0x77};
    memcpy(bytes, noise, sizeof noise);
    n += sizeof noise;
    for (int k = 0; k < 12; ++k) {
        const short v[4] = {(short)(1000 * k), (short)(-500 * k), (short)(k - 6), 2500};
        n += wit_frame(bytes + n, 0x52, v);
        if (k == 4)
            bytes[n - 4] ^= 0x10; /* corrupt frame 4: checksum error */
    }
    double rate[64 * 3];
    gyrf_source *s = NULL;
    const size_t got = read_over_pty("baud=115200&proto=witmotion", bytes, n, 11, rate, &s);
    assert_int_equal(got, 11);
    size_t axes = 0;
    double hz = -1;
    const char *unit = NULL;
    assert_int_equal(gyrf_source_info(s, &axes, &hz, &unit), GYRF_OK);
    assert_int_equal(axes, 3);
    assert_string_equal(unit, "deg/s");
    /* Frames 0..3 and 5..11 arrive, in order, decoded exactly. */
    for (size_t i = 0; i < got; ++i) {
        const int k = (int)(i < 4 ? i : i + 1);
        assert_true(rate[3 * i] == 1000.0 * k / 32768.0 * 2000.0);
        assert_true(rate[3 * i + 1] == -500.0 * k / 32768.0 * 2000.0);
        assert_true(rate[3 * i + 2] == (k - 6) / 32768.0 * 2000.0);
    }
    uint64_t cs = 0;
    assert_int_equal(gyrf_source_stats(s, NULL, NULL, &cs, NULL), GYRF_OK);
    assert_true(cs == 1);
    gyrf_source_close(s);
}

static void test_vectornav_over_pty(void **state)
{
    (void)state;
    char text[2048] = "\xff\xfe line noise\r\n";
    for (int k = 0; k < 6; ++k) {
        char body[256], line[300];
        snprintf(body, sizeof body, "VNIMU,+0.1,+0.2,+0.3,+0.01,-0.02,-9.81,%+.4f,%+.4f,%+.4f,+25.1,+101.3", 0.01 * k,
                 -0.02 * k, 0.5);
        unsigned char sum = 0;
        for (const char *c = body; *c; ++c)
            sum ^= (unsigned char)*c;
        snprintf(line, sizeof line, "$%s*%02X\r\n", body, k == 2 ? (unsigned)(sum ^ 1u) : (unsigned)sum);
        strcat(text, line);
    }
    double rate[64 * 3];
    gyrf_source *s = NULL;
    const size_t got = read_over_pty("proto=vectornav&baud=921600", (const unsigned char *)text, strlen(text), 5, rate, &s);
    assert_int_equal(got, 5);
    assert_true(fabs(rate[3 * 2] - 0.03) < 1e-12 && fabs(rate[3 * 2 + 1] + 0.06) < 1e-12 && rate[3 * 2 + 2] == 0.5);
    uint64_t cs = 0;
    gyrf_source_stats(s, NULL, NULL, &cs, NULL);
    assert_true(cs == 1);
    gyrf_source_close(s);
}

static void test_ascii_over_pty(void **state)
{
    (void)state;
    const char *text = "t,x,y,z\n0.00,1.5,2.5,3.5\n0.01,oops,1,2\n0.02,-1,-2,-3\n";
    double rate[64 * 3];
    gyrf_source *s = NULL;
    const size_t got = read_over_pty("proto=ascii&sep=comma&cols=1,2,3", (const unsigned char *)text, strlen(text), 2, rate, &s);
    assert_int_equal(got, 2);
    assert_true(rate[0] == 1.5 && rate[5] == -3.0);
    uint64_t bad = 0;
    gyrf_source_stats(s, NULL, NULL, NULL, &bad);
    assert_true(bad == 2); /* the header line and "oops" */
    gyrf_source_close(s);
}

/* Bursts: 10 ASCII lines every 100 ms (a sender that buffers). Each sample
 * gets its own stamp, increasing, and the stamps follow the sender's rate,
 * with and without rate= given. The truth is what the sender itself
 * recorded: its own send times on CLOCK_MONOTONIC (the clock behind
 * std::chrono::steady_clock), not the nominal 100 ms of its sleeps, which
 * overshoot on a loaded machine. */
#define BURSTS 20
struct burst_feed {
    int fd;
    int bursts;
    double sent[BURSTS]; /* s on CLOCK_MONOTONIC, after each burst's write */
};

static double monotonic_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void *burst_writer(void *arg)
{
    struct burst_feed *f = arg;
    char line[64];
    for (int b = 0; b < f->bursts; ++b) {
        char block[1024] = "";
        for (int k = 0; k < 10; ++k) {
            snprintf(line, sizeof line, "%d,0.5,-0.5\n", b * 10 + k);
            strcat(block, line);
        }
        if (write(f->fd, block, strlen(block)) < 0)
            break;
        f->sent[b] = monotonic_s();
        usleep(100000);
    }
    return NULL;
}

static int compare_doubles(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Least-squares slope of y[i] against x0 + i * dx, i in [0, n). */
static double ls_slope(const double *y, size_t n, double x0, double dx)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < n; ++i) {
        const double x = x0 + dx * (double)i;
        sx += x;
        sy += y[i];
        sxx += x * x;
        sxy += x * y[i];
    }
    return ((double)n * sxy - sx * sy) / ((double)n * sxx - sx * sx);
}

static void test_serial_bursts_stamped_per_sample(void **state)
{
    (void)state;
    const char *queries[2] = {"proto=ascii", "proto=ascii&rate=100"};
    for (int q = 0; q < 2; ++q) {
        int master, slave;
        char name[128];
        assert_int_equal(openpty(&master, &slave, name, NULL, NULL), 0);
        struct termios tio;
        tcgetattr(slave, &tio);
        cfmakeraw(&tio);
        tcsetattr(slave, TCSANOW, &tio);
        char uri[256];
        snprintf(uri, sizeof uri, "serial:%s?%s", name, queries[q]);
        gyrf_source *s = NULL;
        assert_int_equal(gyrf_source_open(&s, uri), GYRF_OK);
        double rate_hz = -1;
        gyrf_source_info(s, NULL, &rate_hz, NULL);
        assert_true(rate_hz == (q == 0 ? 0.0 : 100.0));
        static struct burst_feed f;
        memset(&f, 0, sizeof f);
        f.fd = master;
        f.bursts = BURSTS;
        pthread_t th;
        assert_int_equal(pthread_create(&th, NULL, burst_writer, &f), 0);
        static double t[400], v[1200];
        size_t got = 0;
        for (int tries = 0; tries < 400 && got < 200; ++tries) {
            size_t c = 0;
            assert_int_equal(gyrf_source_read(s, t + got, v + 3 * got, 400 - got, &c, 50), GYRF_OK);
            got += c;
        }
        pthread_join(th, NULL);
        assert_int_equal(got, 200);
        size_t increasing = 0;
        for (size_t k = 1; k < got; ++k)
            increasing += t[k] > t[k - 1];
        assert_int_equal(increasing, got - 1);
        for (size_t k = 0; k < got; ++k)
            assert_true(v[3 * k] == (double)k); /* nothing lost, in order */
        /* The sender's period per sample: the slope of its send times over
         * bursts 1.. (the rate is measured from the arrivals after the
         * first), a burst being 10 samples. */
        const double sender = ls_slope(f.sent + 1, BURSTS - 1, 10.0, 10.0);
        /* The source's: the slope of its stamps over the same samples. */
        const double slope = ls_slope(t + 10, got - 10, 10.0, 1.0);
        printf("# %s: 200 samples, 200 distinct stamps, slope %.5f s per sample, sender's %.5f\n", queries[q], slope,
               sender);
        assert_true(fabs(slope / sender - 1.0) < 0.1);
        /* The same stamps through the source's stamp grid. Without rate=:
         * the sender's rate (within 10 %, as the slope). With rate=100 the
         * stamps are a 10 ms grid whose holes are the sender's pauses (its
         * sleeps overshoot on a busy machine: the sender falls to ~90 Hz):
         * the grid's rate is the configured one. */
        gyrf_stamp_quality sq;
        memset(&sq, 0, sizeof sq);
        sq.struct_size = sizeof sq;
        assert_int_equal(gyrf_source_stamp_quality(s, &sq), GYRF_OK);
        printf("# %s: stamp grid %.3f Hz, %llu samples, %llu missing\n", queries[q], sq.rate_hz,
               (unsigned long long)sq.samples, (unsigned long long)sq.missing);
        assert_int_equal(sq.samples, 200);
        if (q == 0)
            assert_true(fabs(sq.rate_hz * sender - 1.0) < 0.1);
        else
            assert_true(fabs(sq.rate_hz / 100.0 - 1.0) < 0.02); /* the first read spread: up to ~0.7 % */
        if (q == 1) {
            /* rate=100 given: inside a burst (one write, one read) the
             * samples are a period apart, 10 ms to rounding; the median of
             * those steps, so that a burst split across reads cannot sway it. */
            static double steps[200];
            size_t m = 0;
            for (size_t k = 1; k < got; ++k)
                if (k % 10 != 0)
                    steps[m++] = t[k] - t[k - 1];
            qsort(steps, m, sizeof steps[0], compare_doubles);
            printf("# rate=100: median step inside a burst %.9f s\n", steps[m / 2]);
            assert_true(fabs(steps[m / 2] - 0.01) < 1e-6);
        }
        gyrf_source_close(s);
        close(slave);
        close(master);
    }
}

/* The port disappears (the other end of the pty closes): a clean GYRF_E_IO. */
static void test_port_disappears(void **state)
{
    (void)state;
    int master, slave;
    char name[128];
    assert_int_equal(openpty(&master, &slave, name, NULL, NULL), 0);
    char uri[256];
    snprintf(uri, sizeof uri, "serial:%s?proto=witmotion", name);
    gyrf_source *s = NULL;
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_OK);
    close(slave);
    close(master); /* hang-up */
    double t[4], v[12];
    size_t c = 0;
    gyrf_status st = GYRF_OK;
    for (int i = 0; i < 20 && st == GYRF_OK; ++i)
        st = gyrf_source_read(s, t, v, 4, &c, 20);
    printf("# after hang-up: %s: %s\n", gyrf_strerror(st), gyrf_source_last_error(s));
    assert_int_equal(st, GYRF_E_IO);
    assert_non_null(strstr(gyrf_source_last_error(s), "disappeared"));
    gyrf_source_close(s);
}

static void expect_open_error(const char *uri, gyrf_status want, const char *text)
{
    gyrf_source *s = (gyrf_source *)0x1;
    const gyrf_status st = gyrf_source_open(&s, uri);
    printf("# %s -> %s: %s\n", uri, gyrf_strerror(st), gyrf_source_open_error());
    assert_int_equal(st, want);
    assert_null(s);
    assert_non_null(strstr(gyrf_source_open_error(), text));
}

static void test_bad_sources(void **state)
{
    (void)state;
    int master, slave;
    char name[128];
    assert_int_equal(openpty(&master, &slave, name, NULL, NULL), 0);
    char uri[256];
    expect_open_error("serial:/dev/does-not-exist?proto=witmotion", GYRF_E_IO, "No such file");
    snprintf(uri, sizeof uri, "serial:%s?baud=12345&proto=witmotion", name);
    expect_open_error(uri, GYRF_E_INVALID_ARG, "baud 12345");
    snprintf(uri, sizeof uri, "serial:%s?baud=fast&proto=witmotion", name);
    expect_open_error(uri, GYRF_E_INVALID_ARG, "baud=fast");
    snprintf(uri, sizeof uri, "serial:%s?proto=nmea2000", name);
    expect_open_error(uri, GYRF_E_INVALID_ARG, "unknown protocol \"nmea2000\"");
    snprintf(uri, sizeof uri, "serial:%s", name);
    expect_open_error(uri, GYRF_E_INVALID_ARG, "proto= is required (witmotion, vectornav or ascii)");
    /* ascii's own options are refused for the others, and checked. */
    snprintf(uri, sizeof uri, "serial:%s?proto=witmotion&sep=tab", name);
    expect_open_error(uri, GYRF_E_INVALID_ARG, "unknown option \"sep\"");
    snprintf(uri, sizeof uri, "serial:%s?proto=ascii&sep=pipe", name);
    expect_open_error(uri, GYRF_E_INVALID_ARG, "sep=pipe: comma, tab, space or semicolon");
    snprintf(uri, sizeof uri, "serial:%s?proto=ascii&cols=1,2", name);
    expect_open_error(uri, GYRF_E_INVALID_ARG, "cols=1,2: three");
    /* The protocol table through the C API. */
    const char *protos[] = {"witmotion", "vectornav", "ascii"};
    for (int i = 0; i < 3; ++i) {
        assert_string_equal(gyrf_protocol_name(i), protos[i]);
        assert_non_null(gyrf_protocol_description(i));
    }
    assert_null(gyrf_protocol_name(3));
    assert_null(gyrf_protocol_name(-1));
    assert_null(gyrf_protocol_description(3));
    expect_open_error("serial:/dev/null?proto=witmotion", GYRF_E_IO, "not a serial port");
    expect_open_error("usb:1234", GYRF_E_INVALID_ARG, "unknown source kind");
    expect_open_error("iio", GYRF_E_INVALID_ARG, "expected iio:NAME");
    /* IIO: no such device; a device with no gyro channel (a fake tree). */
    char root[] = "/tmp/gyrf-src-XXXXXX";
    assert_non_null(mkdtemp(root));
    char path[512];
    snprintf(path, sizeof path, "%s/iio:device0", root);
    mkdir(path, 0755);
    snprintf(path, sizeof path, "%s/iio:device0/name", root);
    FILE *f = fopen(path, "w");
    fputs("adxl345\n", f);
    fclose(f);
    snprintf(uri, sizeof uri, "iio:mpu6050?sysfs=%s&dev=%s", root, root);
    expect_open_error(uri, GYRF_E_IO, "no such device");
    snprintf(uri, sizeof uri, "iio:adxl345?sysfs=%s&dev=%s", root, root);
    expect_open_error(uri, GYRF_E_BAD_DATA, "no gyro channels");
    snprintf(uri, sizeof uri, "iio:0?sysfs=%s&colour=blue", root);
    expect_open_error(uri, GYRF_E_INVALID_ARG, "unknown option \"colour\"");
    snprintf(path, sizeof path, "rm -rf %s", root);
    assert_int_equal(system(path), 0);
    assert_int_equal(gyrf_source_open(NULL, "iio:0"), GYRF_E_INVALID_ARG);
    gyrf_source_close(NULL);
    close(slave);
    close(master);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_witmotion_over_pty),
        cmocka_unit_test(test_witmotion_accel_over_pty),
        cmocka_unit_test(test_vectornav_over_pty),
        cmocka_unit_test(test_ascii_over_pty),
        cmocka_unit_test(test_serial_bursts_stamped_per_sample),
        cmocka_unit_test(test_port_disappears),
        cmocka_unit_test(test_bad_sources),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
