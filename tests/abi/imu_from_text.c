/* Kalibr's imu.yaml from a text recording, with nothing but the installed
 * headers and libgyrf: the file read by gyrf_recording_open (columns, scales,
 * the time column's sample grid or the preamble's rate), the axes
 * characterised by gyrf_imu, the file written by gyrf_imu_write.
 * check-install.sh compares its bytes with `gyrf imu FILE ... --format kalibr`.
 * usage: imu_from_text FILE GYRO_COLUMNS deg/s|rad/s SCALE TIME_COLUMN|- ACCEL_COLUMNS|- ACCEL_SCALE OUT.yaml */
#include <gyrf/gyrf.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char *what, const char *detail)
{
    fprintf(stderr, "imu_from_text: %s: %s\n", what, detail);
    return 1;
}

int main(int argc, char **argv)
{
    if (argc != 9)
        return fail("usage", "imu_from_text FILE GYRO_COLUMNS UNIT SCALE TIME_COLUMN|- ACCEL_COLUMNS|- ACCEL_SCALE OUT");
    gyrf_recording_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.columns = argv[2];
    o.scale = strtod(argv[4], NULL);
    o.time_column = strcmp(argv[5], "-") == 0 ? NULL : argv[5];
    o.accel_columns = strcmp(argv[6], "-") == 0 ? NULL : argv[6];
    o.accel_scale = strtod(argv[7], NULL);
    gyrf_recording *r = NULL;
    if (gyrf_recording_open(&r, argv[1], &o) != GYRF_OK)
        return fail(argv[1], gyrf_recording_open_error());
    size_t rows = 0, columns = 0;
    double preamble_rate = 0.0;
    gyrf_recording_info(r, &rows, &columns, &preamble_rate, NULL);

    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    const int stamped = gyrf_recording_stamp_quality(r, &q, NULL, 0, NULL) == GYRF_OK;
    if (!stamped && !(preamble_rate > 0.0))
        return fail(argv[1], "no time column and no Fs preamble");

    gyrf_imu *imu = NULL;
    if (gyrf_imu_create(&imu) != GYRF_OK)
        return fail("gyrf_imu_create", "out of memory");
    gyrf_imu_record rec;
    memset(&rec, 0, sizeof rec);
    rec.struct_size = sizeof rec;
    rec.file = argv[1];
    rec.topic = "";
    rec.rate_hz = stamped ? q.rate_hz : preamble_rate;
    rec.rate_from_stamps = stamped;
    rec.stamps = stamped ? &q : NULL;
    if (gyrf_imu_set_record(imu, &rec) != GYRF_OK)
        return fail("gyrf_imu_set_record", gyrf_imu_last_error(imu));
    const gyrf_imu_unit gyro_unit = strcmp(argv[3], "deg/s") == 0 ? GYRF_IMU_DEG_S : GYRF_IMU_RAD_S;
    for (size_t k = 0; k < columns; ++k) {
        const char *name = NULL;
        int accel = 0;
        const double *values = NULL;
        gyrf_recording_column(r, k, &name, &accel, &values);
        if (gyrf_imu_add_axis(imu, name, accel ? GYRF_IMU_M_S2 : gyro_unit, values, rows) != GYRF_OK)
            return fail(name, gyrf_imu_last_error(imu));
    }

    size_t length = 0;
    gyrf_imu_write(imu, "kalibr", NULL, 0, &length);
    char *text = malloc(length + 1);
    if (!text || gyrf_imu_write(imu, "kalibr", text, length + 1, &length) != GYRF_OK)
        return fail("gyrf_imu_write", gyrf_imu_last_error(imu));
    FILE *out = fopen(argv[8], "wb");
    if (!out || fwrite(text, 1, length, out) != length || fclose(out) != 0)
        return fail(argv[8], "cannot write");
    printf("imu_from_text: %zu rows, %zu columns at %.6g Hz: %s\n", rows, columns, rec.rate_hz, argv[8]);
    free(text);
    gyrf_imu_destroy(imu);
    gyrf_recording_close(r);
    return 0;
}
