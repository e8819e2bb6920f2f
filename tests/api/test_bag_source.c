/* "bag:" sources and gyrf_bag_topics() through the public C API, against the
 * bags of tests/fixtures/bags (written by the formats' reference writers; see
 * its README) and the values their writers recorded in expected/ *.csv. */
#include <gyrf/gyrf.h>

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_ROWS 2000

typedef struct {
    size_t n;
    long long stamp[MAX_ROWS];
    double v[MAX_ROWS][6];
} expected_rows;

static void load_expected(const char *name, expected_rows *e)
{
    char path[512];
    snprintf(path, sizeof path, "%s/expected/%s.csv", GYRF_BAG_DIR, name);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[1024];
    assert_non_null(fgets(line, sizeof line, f)); /* header */
    e->n = 0;
    while (fgets(line, sizeof line, f) && e->n < MAX_ROWS) {
        char *p = line;
        e->stamp[e->n] = strtoll(p, &p, 10);
        (void)strtoll(p + 1, &p, 10); /* receive time */
        for (int a = 0; a < 6; ++a)
            e->v[e->n][a] = strtod(p + 1, &p);
        ++e->n;
    }
    fclose(f);
}

static gyrf_source *open_bag(const char *file, const char *query)
{
    char uri[600];
    snprintf(uri, sizeof uri, "bag:%s/%s%s", GYRF_BAG_DIR, file, query);
    gyrf_source *s = NULL;
    const gyrf_status st = gyrf_source_open(&s, uri);
    if (st != GYRF_OK)
        fprintf(stderr, "%s: %s\n", uri, gyrf_source_open_error());
    assert_int_equal(st, GYRF_OK);
    return s;
}

/* Reads everything in blocks of 50 and compares bit for bit with the writer's values. */
static void check_source(gyrf_source *s, const expected_rows *e, size_t axes)
{
    size_t n_axes = 0;
    assert_int_equal(gyrf_source_info(s, &n_axes, NULL, NULL), GYRF_OK);
    assert_int_equal(n_axes, axes);
    int64_t t[50];
    double v[50 * 6];
    size_t total = 0, count = 0;
    int ended = 0;
    for (;;) {
        assert_int_equal(gyrf_source_read_ns(s, t, v, 50, &count, 0), GYRF_OK);
        if (count == 0)
            break;
        for (size_t i = 0; i < count; ++i, ++total) {
            assert_true(total < e->n);
            assert_int_equal(t[i], e->stamp[total]);
            for (size_t a = 0; a < axes; ++a)
                assert_memory_equal(&v[i * axes + a], &e->v[total][a], sizeof(double));
        }
    }
    assert_int_equal(total, e->n);
    assert_int_equal(gyrf_source_ended(s, &ended), GYRF_OK);
    assert_int_equal(ended, 1);
}

static void test_every_format(void **state)
{
    (void)state;
    static expected_rows e;
    const char *files[][2] = {
        {"imu_zstd.mcap", "imu_1000"},     {"imu_unindexed.mcap", "imu_1000"}, {"imu_lz4.bag", "ros1_imu_1000"},
        {"rosbag2_iron", "rosbag2.imu"}, {"rosbag2_humble", "rosbag2.imu"},
    };
    for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
        load_expected(files[k][1], &e);
        gyrf_source *s = open_bag(files[k][0], "");
        const char *name = NULL, *unit = NULL;
        assert_int_equal(gyrf_source_channel(s, 0, &name, &unit), GYRF_OK);
        assert_string_equal(name, "gyro_x");
        assert_string_equal(unit, "rad/s");
        assert_int_equal(gyrf_source_channel(s, 5, &name, &unit), GYRF_OK);
        assert_string_equal(name, "accel_z");
        assert_string_equal(unit, "m/s^2");
        assert_int_equal(gyrf_source_channel(s, 6, &name, &unit), GYRF_E_INVALID_ARG);
        check_source(s, &e, 6);
        uint64_t gaps = 9, lost = 9, back = 9, dup = 9;
        assert_int_equal(gyrf_source_stats(s, &gaps, &lost, NULL, NULL), GYRF_OK);
        assert_int_equal(gyrf_source_stamp_stats(s, &back, &dup), GYRF_OK);
        assert_int_equal(gaps, 0);
        assert_int_equal(lost, 0);
        assert_int_equal(back, 0);
        assert_int_equal(dup, 0);
        gyrf_source_close(s);
    }
}

static void test_topics_and_choice(void **state)
{
    (void)state;
    static expected_rows e;
    char path[512];
    snprintf(path, sizeof path, "%s/two_imus.mcap", GYRF_BAG_DIR);
    size_t count = 0;
    const char *format = NULL;
    assert_int_equal(gyrf_bag_topics(path, NULL, 0, &count, &format), GYRF_OK);
    assert_int_equal(count, 4);
    assert_string_equal(format, "MCAP");
    gyrf_bag_topic topics[4];
    for (int i = 0; i < 4; ++i)
        topics[i].struct_size = sizeof topics[i];
    assert_int_equal(gyrf_bag_topics(path, topics, 4, &count, NULL), GYRF_OK);
    assert_string_equal(topics[1].name, "/imu1/data");
    assert_string_equal(topics[1].type, "sensor_msgs/msg/Imu");
    assert_int_equal(topics[1].messages, 300);
    assert_int_equal(topics[1].holds_imu, 1);
    assert_int_equal(topics[2].holds_imu, 1); /* Vector3Stamped */
    assert_int_equal(topics[3].holds_imu, 0); /* String */

    /* Two Imu topics: no default; the message lists the topics. */
    gyrf_source *s = NULL;
    char uri[600];
    snprintf(uri, sizeof uri, "bag:%s", path);
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_E_INVALID_ARG);
    assert_null(s);
    assert_non_null(strstr(gyrf_source_open_error(), "/imu0/data  sensor_msgs/msg/Imu  600 messages"));

    /* /imu0/data lost 10 samples after its 300th: one gap, found as for IIO. */
    load_expected("two_imus.imu0", &e);
    s = open_bag("two_imus.mcap", "?topic=/imu0/data");
    check_source(s, &e, 6);
    uint64_t gaps = 0, lost = 0;
    assert_int_equal(gyrf_source_stats(s, &gaps, &lost, NULL, NULL), GYRF_OK);
    assert_int_equal(gaps, 1);
    assert_int_equal(lost, 10);
    gyrf_source_close(s);

    load_expected("two_imus.imu1", &e);
    s = open_bag("two_imus.mcap", "?topic=/imu1/data");
    check_source(s, &e, 6);
    uint64_t back = 0, dup = 0;
    assert_int_equal(gyrf_source_stamp_stats(s, &back, &dup), GYRF_OK);
    assert_int_equal(back, 1);
    assert_int_equal(dup, 1);
    gyrf_source_close(s);

    load_expected("two_imus.gyro", &e);
    s = open_bag("two_imus.mcap", "?topic=/gyro");
    check_source(s, &e, 3);
    gyrf_source_close(s);

    load_expected("ros1_custom.bundle", &e);
    s = open_bag("ros1_custom.bag", "?topic=/vectornav/imu&field=imu.angular_velocity");
    check_source(s, &e, 6);
    gyrf_source_close(s);
}

static void test_errors(void **state)
{
    (void)state;
    gyrf_source *s = NULL;
    char uri[600];
    snprintf(uri, sizeof uri, "bag:%s/imu_plain.mcap?topic=/nope", GYRF_BAG_DIR);
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_E_INVALID_ARG);
    assert_non_null(strstr(gyrf_source_open_error(), "no topic /nope; the bag has:\n  /imu/data  sensor_msgs/msg/Imu  1000 messages"));
    snprintf(uri, sizeof uri, "bag:%s/imu_plain.mcap?pace=slow", GYRF_BAG_DIR);
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_E_INVALID_ARG);
    snprintf(uri, sizeof uri, "bag:%s/no-such.mcap", GYRF_BAG_DIR);
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_E_IO);
    assert_non_null(strstr(gyrf_source_open_error(), "no-such.mcap"));
    snprintf(uri, sizeof uri, "bag:%s/README.md", GYRF_BAG_DIR);
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_E_BAD_DATA);
    assert_non_null(strstr(gyrf_source_open_error(), "not a bag"));
    size_t count = 0;
    assert_int_equal(gyrf_bag_topics(NULL, NULL, 0, &count, NULL), GYRF_E_INVALID_ARG);
}

/* gyrf_source_notes on the hostile bags of tests/fixtures/hostile: a ROS 1
 * chunk info giving one chunk no messages (patched after python3-rosbag
 * wrote it) and an MCAP chunk index naming the wrong channel (patched, CRC
 * valid): every message read, and both contradictions said. */
static void read_to_end(gyrf_source *s, size_t *n)
{
    double t[256], v[256 * 6];
    size_t count = 0;
    *n = 0;
    for (;;) {
        assert_int_equal(gyrf_source_read(s, t, v, 256, &count, 0), GYRF_OK);
        *n += count;
        int ended = 0;
        gyrf_source_ended(s, &ended);
        if (count == 0 && ended)
            break;
    }
}

static void test_notes(void **state)
{
    (void)state;
    char uri[600];
    gyrf_source *s = NULL;
    const char *text = NULL;
    size_t n = 0;
    snprintf(uri, sizeof uri, "bag:%s/../hostile/chunkinfo0.bag", GYRF_BAG_DIR);
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_OK);
    assert_int_equal(gyrf_source_notes(s, &text), GYRF_OK);
    assert_string_equal(text, ""); /* nothing read yet */
    read_to_end(s, &n);
    assert_int_equal(n, 1000);
    assert_int_equal(gyrf_source_notes(s, &text), GYRF_OK);
    assert_non_null(strstr(text, "its index data 57; the chunk was read"));
    assert_non_null(strstr(text, "\n"));
    assert_non_null(strstr(text, "the bag's index says 943 messages on /imu, 1000 were read"));
    assert_int_equal(gyrf_source_notes(s, NULL), GYRF_E_INVALID_ARG);
    gyrf_source_close(s);
    snprintf(uri, sizeof uri, "bag:%s/../hostile/misassigned.mcap?topic=/imu", GYRF_BAG_DIR);
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_OK);
    read_to_end(s, &n);
    assert_int_equal(n, 200);
    assert_int_equal(gyrf_source_notes(s, &text), GYRF_OK);
    assert_non_null(strstr(text, "the summary's chunk index lists none of /imu's messages"));
    assert_null(strstr(text, "were read")); /* the counts agree once the chunk is read */
    gyrf_source_close(s);
    /* A bag that agrees with its index: no notes. */
    snprintf(uri, sizeof uri, "bag:%s/imu_zstd.mcap", GYRF_BAG_DIR);
    assert_int_equal(gyrf_source_open(&s, uri), GYRF_OK);
    read_to_end(s, &n);
    assert_int_equal(gyrf_source_notes(s, &text), GYRF_OK);
    assert_string_equal(text, "");
    gyrf_source_close(s);
}

/* The one sniffer, gyrf_bag_probe, on files written by each format's own
 * writer (the fixtures' README), a ROS 2 bag folder, a text file, and a FIFO
 * and an empty file named as bags (by their names, the FIFO never read). */
static void test_probe(void **state)
{
    (void)state;
    char path[512];
    int f = 99;
    const struct {
        const char *file;
        const char *format;
    } files[] = {{"imu_zstd.mcap", "mcap"}, {"imu_lz4.bag", "ros1"}, {"rosbag2_humble/rosbag2_humble_0.db3", "ros2-sqlite"},
                 {"imu_tools/ardrone_imu.bag", "ros1"}, {"../ulog/sample_log_small.ulg", "ulog"}};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        snprintf(path, sizeof path, "%s/%s", GYRF_BAG_DIR, files[i].file);
        assert_int_equal(gyrf_bag_probe(path, &f), GYRF_OK);
        assert_true(f >= 0);
        assert_string_equal(gyrf_bag_format_name(f), files[i].format);
    }
    snprintf(path, sizeof path, "%s/rosbag2_iron", GYRF_BAG_DIR);
    assert_int_equal(gyrf_bag_probe(path, &f), GYRF_OK);
    assert_int_equal(f, GYRF_BAG_FOLDER);
    snprintf(path, sizeof path, "%s/README.md", GYRF_BAG_DIR);
    assert_int_equal(gyrf_bag_probe(path, &f), GYRF_OK);
    assert_int_equal(f, GYRF_BAG_NONE);
    assert_int_equal(gyrf_bag_probe("/nonexistent/x.mcap", &f), GYRF_OK);
    assert_int_equal(f, GYRF_BAG_NONE);
    char dir[] = "/tmp/gyrf-probe-XXXXXX";
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/pipe.bag", dir);
    assert_int_equal(mkfifo(path, 0600), 0);
    assert_int_equal(gyrf_bag_probe(path, &f), GYRF_OK); /* would block if it were opened for a read */
    assert_string_equal(gyrf_bag_format_name(f), "ros1");
    unlink(path);
    snprintf(path, sizeof path, "%s/empty.mcap", dir);
    FILE *e = fopen(path, "w");
    assert_non_null(e);
    fclose(e);
    assert_int_equal(gyrf_bag_probe(path, &f), GYRF_OK);
    assert_string_equal(gyrf_bag_format_name(f), "mcap");
    unlink(path);
    rmdir(dir);
    assert_string_equal(gyrf_bag_format_name(3), "ulog");
    assert_string_equal(gyrf_bag_format_description(3), "PX4 ULog");
    assert_string_equal(gyrf_bag_format_name(4), "dataflash");
    assert_string_equal(gyrf_bag_format_description(4), "ArduPilot DataFlash log");
    assert_null(gyrf_bag_format_name(5));
    assert_int_equal(gyrf_bag_format_built(0), 1);
    assert_int_equal(gyrf_bag_probe(NULL, &f), GYRF_E_INVALID_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_format),
        cmocka_unit_test(test_topics_and_choice),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_notes),
        cmocka_unit_test(test_probe),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
