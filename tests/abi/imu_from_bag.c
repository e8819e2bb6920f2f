/* Kalibr's imu.yaml from a ROS bag, with nothing but the installed headers
 * and libgyrf: the bag read through a "bag:" source, its rate and stamps
 * from the source's sample grid, the axes characterised by gyrf_imu, the
 * file written by gyrf_imu_write. check-install.sh compares its bytes with
 * `gyrf imu BAG --format kalibr`.
 * usage: imu_from_bag BAG OUT.yaml */
#include <gyrf/gyrf.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BLOCK 4096

static int fail(const char *what, const char *detail)
{
    fprintf(stderr, "imu_from_bag: %s: %s\n", what, detail);
    return 1;
}

int main(int argc, char **argv)
{
    if (argc != 3)
        return fail("usage", "imu_from_bag BAG OUT.yaml");
    char uri[4096];
    snprintf(uri, sizeof uri, "bag:%s", argv[1]);
    gyrf_source *src = NULL;
    if (gyrf_source_open(&src, uri) != GYRF_OK)
        return fail(argv[1], gyrf_source_open_error());
    size_t axes = 0;
    gyrf_source_info(src, &axes, NULL, NULL);

    /* Every message's channels, one growing array per channel. */
    size_t n = 0, cap = 0;
    double **columns = calloc(axes, sizeof *columns);
    static int64_t t[BLOCK];
    double *block = malloc(BLOCK * axes * sizeof *block);
    if (!columns || !block)
        return fail("memory", "out of memory");
    for (;;) {
        size_t count = 0;
        if (gyrf_source_read_ns(src, t, block, BLOCK, &count, 0) != GYRF_OK)
            return fail(argv[1], gyrf_source_last_error(src));
        if (count == 0) {
            int ended = 0;
            gyrf_source_ended(src, &ended);
            if (ended)
                break;
            continue;
        }
        if (n + count > cap) {
            cap = 2 * (n + count);
            for (size_t c = 0; c < axes; ++c)
                if (!(columns[c] = realloc(columns[c], cap * sizeof **columns)))
                    return fail("memory", "out of memory");
        }
        for (size_t i = 0; i < count; ++i)
            for (size_t c = 0; c < axes; ++c)
                columns[c][n + i] = block[i * axes + c];
        n += count;
    }

    /* The record: the rate of the stamps' grid, its figures, the topic. */
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    if (gyrf_source_stamp_quality(src, &q) != GYRF_OK)
        return fail(argv[1], gyrf_source_last_error(src));
    uint64_t back = 0, repeated = 0;
    gyrf_source_stamp_stats(src, &back, &repeated);
    /* The IMU topic the source read: the bag's only one holding an IMU type. */
    static gyrf_bag_topic topics[64];
    size_t count = 0;
    for (size_t i = 0; i < 64; ++i)
        topics[i].struct_size = sizeof topics[i];
    const char *topic = NULL;
    if (gyrf_bag_topics(argv[1], topics, 64, &count, NULL) == GYRF_OK && count <= 64)
        for (size_t i = 0; i < count; ++i)
            if (topics[i].holds_imu)
                topic = topics[i].name;

    gyrf_imu *imu = NULL;
    if (gyrf_imu_create(&imu) != GYRF_OK)
        return fail("gyrf_imu_create", "out of memory");
    gyrf_imu_record rec;
    memset(&rec, 0, sizeof rec);
    rec.struct_size = sizeof rec;
    rec.file = argv[1];
    rec.topic = topic;
    rec.rate_hz = q.rate_hz;
    rec.rate_from_stamps = 1;
    rec.stamps = &q;
    rec.stamps_back = back;
    rec.stamps_repeated = repeated;
    if (gyrf_imu_set_record(imu, &rec) != GYRF_OK)
        return fail("gyrf_imu_set_record", gyrf_imu_last_error(imu));
    for (size_t c = 0; c < axes; ++c) {
        const char *name = NULL, *unit = NULL;
        gyrf_source_channel(src, c, &name, &unit);
        const gyrf_imu_unit u = strcmp(unit, "m/s^2") == 0 ? GYRF_IMU_M_S2 : GYRF_IMU_RAD_S;
        if (gyrf_imu_add_axis(imu, name, u, columns[c], n) != GYRF_OK)
            return fail(name, gyrf_imu_last_error(imu));
    }

    size_t length = 0;
    gyrf_imu_write(imu, "kalibr", NULL, 0, &length);
    char *text = malloc(length + 1);
    if (!text || gyrf_imu_write(imu, "kalibr", text, length + 1, &length) != GYRF_OK)
        return fail("gyrf_imu_write", gyrf_imu_last_error(imu));
    FILE *out = fopen(argv[2], "wb");
    if (!out || fwrite(text, 1, length, out) != length || fclose(out) != 0)
        return fail(argv[2], "cannot write");
    printf("imu_from_bag: %zu messages, %zu channels at %.6g Hz: %s\n", n, axes, q.rate_hz, argv[2]);
    free(text);
    gyrf_imu_destroy(imu);
    gyrf_source_close(src);
    for (size_t c = 0; c < axes; ++c)
        free(columns[c]);
    free(columns);
    free(block);
    return 0;
}
