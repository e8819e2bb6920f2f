/* A lot's statistics by sensor axis (gyrf-lot.h, gyrf_imu_axis_index in
 * gyrf-imu.h), through the C API. The names are the ones real recordings
 * carry, each with where it comes from: a mixed lot's rows must meet in one
 * group per sensor axis whatever each file calls its axes, and a name that
 * names no single axis must stay a group of its own. */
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

struct named_axis {
    const char *name;
    gyrf_imu_sensor sensor;
    int axis; /* -1: names no single axis */
    const char *source;
};

static const struct named_axis kNames[] = {
    {"gyro_x", GYRF_IMU_GYROSCOPE, 0, "gyrf's own bag channels"},
    {"accel_z", GYRF_IMU_ACCELEROMETER, 2, "gyrf's own bag channels"},
    {"angular_velocity.y", GYRF_IMU_GYROSCOPE, 1, "ROS sensor_msgs/Imu field path"},
    {"linear_acceleration.x", GYRF_IMU_ACCELEROMETER, 0, "ROS sensor_msgs/Imu field path"},
    {"w_RS_S_x [rad s^-1]", GYRF_IMU_GYROSCOPE, 0, "EuRoC MAV imu0/data.csv header"},
    {"a_RS_S_z [m s^-2]", GYRF_IMU_ACCELEROMETER, 2, "EuRoC MAV imu0/data.csv header"},
    {"xgyro", GYRF_IMU_GYROSCOPE, 0, "MAVLink RAW_IMU / SCALED_IMU field"},
    {"zacc", GYRF_IMU_ACCELEROMETER, 2, "MAVLink RAW_IMU / SCALED_IMU field"},
    {"GyrY", GYRF_IMU_GYROSCOPE, 1, "ArduPilot DataFlash IMU message field"},
    {"AccX", GYRF_IMU_ACCELEROMETER, 0, "ArduPilot DataFlash IMU message field"},
    {"GyX", GYRF_IMU_GYROSCOPE, 0, "MPU-6050 Arduino sketches (GyX, GyY, GyZ)"},
    {"gy", GYRF_IMU_GYROSCOPE, 1, "bench CSV (gx, gy, gz)"},
    {"gx_dps", GYRF_IMU_GYROSCOPE, 0, "the sunsided MPU6050 file of tests/reference"},
    {"ay_g", GYRF_IMU_ACCELEROMETER, 1, "the sunsided MPU6050 file of tests/reference"},
    {"omega_z", GYRF_IMU_GYROSCOPE, 2, "bench CSV"},
    {"imu0_gyro_y", GYRF_IMU_GYROSCOPE, 1, "a prefixed channel"},
    /* names that name no single axis */
    {"t_s", GYRF_IMU_GYROSCOPE, -1, "a time column"},
    {"temperature", GYRF_IMU_GYROSCOPE, -1, "a temperature column"},
    {"gx_gy", GYRF_IMU_GYROSCOPE, -1, "two axes in one name"},
    {"x_y", GYRF_IMU_GYROSCOPE, -1, "two axes in one name"},
    {"ax", GYRF_IMU_GYROSCOPE, -1, "an accelerometer's name on a gyro row"},
    {"imu0", GYRF_IMU_GYROSCOPE, -1, "no axis letter"},
    {"", GYRF_IMU_GYROSCOPE, -1, "empty"},
};

static void test_axis_index_of_real_names(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof kNames / sizeof kNames[0]; ++i) {
        const int got = gyrf_imu_axis_index(kNames[i].name, kNames[i].sensor);
        if (got != kNames[i].axis)
            fail_msg("\"%s\" (%s): axis %d, expected %d", kNames[i].name, kNames[i].source, got, kNames[i].axis);
    }
    assert_int_equal(gyrf_imu_axis_index(NULL, GYRF_IMU_GYROSCOPE), -1);
    assert_int_equal(gyrf_imu_axis_index("gyro_x", (gyrf_imu_sensor)7), -1);
}

static void add_row(gyrf_lot *lot, const char *unit, const char *axis, gyrf_imu_sensor sensor, double n)
{
    gyrf_lot_row r;
    memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    r.unit = unit;
    r.axis = axis;
    r.sensor = sensor;
    r.ok = 1;
    r.hours = 2.0;
    r.noise_density = (gyrf_lot_term){n, 0.99 * n, 1.01 * n, 1};
    r.bias_instability = (gyrf_lot_term){NAN, NAN, NAN, 0};
    r.random_walk = (gyrf_lot_term){NAN, NAN, NAN, 0};
    assert_int_equal(gyrf_lot_add_row(lot, &r), GYRF_OK);
}

static char *summary_of(gyrf_lot *lot)
{
    size_t len = 0;
    assert_int_equal(gyrf_lot_judge(lot, 0.0), GYRF_OK);
    assert_int_equal(gyrf_lot_text(lot, 0, GYRF_LOT_SUMMARY_JSON, NULL, 0, &len), GYRF_OK);
    char *text = malloc(len + 1);
    assert_non_null(text);
    assert_int_equal(gyrf_lot_text(lot, 0, GYRF_LOT_SUMMARY_JSON, text, len + 1, &len), GYRF_OK);
    return text;
}

static int count_of(const char *text, const char *needle)
{
    int n = 0;
    for (const char *p = strstr(text, needle); p; p = strstr(p + 1, needle))
        ++n;
    return n;
}

/* Ten units named as a bag names its axes and ten as the sunsided text file
 * does: one group per sensor axis, 20 rows each, listing both names. */
static void test_mixed_lot_one_group_per_axis(void **state)
{
    (void)state;
    gyrf_lot *lot = NULL;
    assert_int_equal(gyrf_lot_create(&lot), GYRF_OK);
    const char *bag[3] = {"gyro_x", "gyro_y", "gyro_z"}, *text[3] = {"gx_dps", "gy_dps", "gz_dps"};
    char unit[32];
    for (int u = 0; u < 20; ++u) {
        snprintf(unit, sizeof unit, "unit_%02d", u);
        for (int a = 0; a < 3; ++a)
            add_row(lot, unit, u < 10 ? bag[a] : text[a], GYRF_IMU_GYROSCOPE, 1e-4 * (1.0 + 0.01 * u + 0.3 * a));
    }
    char *s = summary_of(lot);
    assert_int_equal(count_of(s, "\"term\": \"noise_density\""), 3);
    assert_int_equal(count_of(s, "\"count\": 20"), 3);
    assert_non_null(strstr(s, "\"axis\": \"x\""));
    assert_non_null(strstr(s, "\"axis\": \"z\""));
    assert_non_null(strstr(s, "\"gx_dps\""));
    assert_non_null(strstr(s, "\"gyro_x\""));
    free(s);

    /* The caller's word comes first: gx_dps kept apart is a group of its own. */
    assert_int_equal(gyrf_lot_map_axis(lot, "gx_dps", ""), GYRF_OK);
    s = summary_of(lot);
    assert_int_equal(count_of(s, "\"term\": \"noise_density\""), 4);
    assert_non_null(strstr(s, "\"axis\": \"gx_dps\""));
    assert_int_equal(count_of(s, "\"count\": 10"), 2);
    free(s);

    /* A wrong axis is refused and changes nothing. */
    assert_int_equal(gyrf_lot_map_axis(lot, "gx_dps", "w"), GYRF_E_INVALID_ARG);
    assert_non_null(strstr(gyrf_lot_last_error(lot), "x, y, z"));
    assert_int_equal(gyrf_lot_map_axis(lot, NULL, "x"), GYRF_E_INVALID_ARG);
    s = summary_of(lot);
    assert_int_equal(count_of(s, "\"term\": \"noise_density\""), 4);
    free(s);

    /* A name the rule cannot read, mapped by the caller, joins its axis. */
    add_row(lot, "unit_odd", "channel_1", GYRF_IMU_GYROSCOPE, 1.05e-4);
    s = summary_of(lot);
    assert_int_equal(count_of(s, "\"term\": \"noise_density\""), 5);
    free(s);
    assert_int_equal(gyrf_lot_map_axis(lot, "channel_1", "x"), GYRF_OK);
    assert_int_equal(gyrf_lot_map_axis(lot, "gx_dps", "x"), GYRF_OK);
    s = summary_of(lot);
    assert_int_equal(count_of(s, "\"term\": \"noise_density\""), 3);
    assert_int_equal(count_of(s, "\"count\": 21"), 1);
    free(s);
    gyrf_lot_destroy(lot);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axis_index_of_real_names),
        cmocka_unit_test(test_mixed_lot_one_group_per_axis),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
