/* gyrf-source.h: gyro sources behind one handle, whatever the transport:
 * a Linux IIO device, an IMU on a serial port, or a recorded ROS bag. A navigation stack reads
 * blocks of time-stamped angular-rate samples without knowing where they come
 * from.
 *
 * Source URIs:
 *   iio:NAME or iio:N          an IIO device by driver name or index; query
 *                              options: rate=HZ (writes sampling_frequency),
 *                              buffer=N (buffer length), sysfs=DIR and dev=DIR
 *                              (the roots; defaults /sys/bus/iio/devices, /dev),
 *                              accel=1 (also its in_accel_* channels, m/s^2,
 *                              after the gyro's; none: GYRF_E_BAD_DATA)
 *   serial:PATH                a serial port; options: baud=115200 (default),
 *                              proto=witmotion|vectornav|ascii (required),
 *                              for ascii sep=comma|tab|space|semicolon and
 *                              cols=X,Y,Z (0-based fields, default 0,1,2),
 *                              for witmotion and vectornav accel=1 (six
 *                              channels: the gyro, then the accelerometer in
 *                              m/s^2; WitMotion pairs each 0x52 rate frame
 *                              with the 0x51 acceleration frame before it,
 *                              a rate frame without one counts as malformed),
 *                              rate=HZ (the sender's rate, if known)
 *   bag:PATH                   a recorded bag replayed: an MCAP file, a ROS 1
 *                              bag (2.0), a ROS 2 SQLite .db3 or a ROS 2 bag
 *                              folder (metadata.yaml); options: topic=NAME
 *                              (default: the only sensor_msgs/Imu topic, else
 *                              the only topic holding an IMU reading; several
 *                              or none: GYRF_E_INVALID_ARG listing them),
 *                              field=PATH (the gyro vector's field in a vendor
 *                              type, e.g. imu.angular_velocity), pace=fast
 *                              (default: as fast as it can be read) or
 *                              pace=realtime (at the bag's own rate, from its
 *                              stamps). Needs a build with the mcap, rosbag1
 *                              or rosbag2 feature (else GYRF_E_UNSUPPORTED).
 * e.g. "iio:mpu6050?rate=200", "serial:/dev/ttyUSB0?baud=115200&proto=witmotion",
 * "bag:run1.mcap?topic=/imu/data".
 *
 * Units: IIO gives rad/s (the kernel's unit: (raw + offset) x scale);
 * VectorNav rad/s; WitMotion deg/s; ASCII the sender's (gyrf_source_info
 * says which). A bag gives 6 channels, gyro x, y, z in rad/s then
 * accelerometer x, y, z in m/s^2 (the units of sensor_msgs/Imu), or the 3
 * gyro channels when its type has no accelerometer (gyrf_source_channel
 * names each). Bag stamps: each message's header stamp (ns since the epoch,
 * exact through gyrf_source_read_ns), the bag's receive time when the type
 * has no header or its first stamp is zero; stamps that go back or repeat are
 * handed out as they are and counted (gyrf_source_stamp_stats); gaps and
 * lost samples from the sample grid of the stamps handed out
 * (gyrf_source_stamp_quality: header.seq tells losses from stalls). Time stamps: IIO's timestamp channel (s), else sample count /
 * rate; serial: seconds since open on the host's monotonic clock, one stamp per
 * sample, on a line of slope one period (rate=, else the rate measured from
 * the arrivals so far) through the earliest arrival seen, so that a read that
 * comes late (a busy host) is stamped where its samples were taken; the line
 * is raised where a read's first sample would fall before the previous read
 * by more than the largest read (the sensor paused: the hole stays), and a
 * read is spread evenly up to the line where it would reach back before the
 * previous read's stamps (rate not known yet). Stamps always increase and
 * never pass their read's arrival (docs/sources.md). IIO devices open only as a character device
 * (or a FIFO, which tests and simulators use); a _scale or _offset attribute
 * that is not one finite number, a malformed _index, or buffer=0 is an error.
 *
 * Thread-safety: one reader thread per handle; different handles are
 * independent. Errors: gyrf_status, with gyrf_source_last_error() detail. */
#ifndef GYRF_SOURCE_H
#define GYRF_SOURCE_H

#include <gyrf/gyrf-common.h>
#include <gyrf/gyrf-time.h>

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gyrf_source gyrf_source;

/* Open a source (URI above) into *out; the caller frees it with
 * gyrf_source_close(). Errors: GYRF_E_INVALID_ARG (a malformed URI, unknown
 * protocol, unsupported baud), GYRF_E_IO (no such device or port, permission
 * denied, device busy: the message of gyrf_source_open_error() says which),
 * GYRF_E_BAD_DATA (a device with no gyro channels), GYRF_E_UNSUPPORTED (an IIO
 * device without a buffer). On failure *out is NULL. Since 0.2. */
GYRF_API gyrf_status gyrf_source_open(gyrf_source **out, const char *uri) GYRF_NOEXCEPT;

/* The last gyrf_source_open() or gyrf_iio_list() failure's message on this thread. Never
 * NULL. Since 0.2. */
GYRF_API const char *gyrf_source_open_error(void) GYRF_NOEXCEPT;

/* Axes per sample (3 for the serial protocols; the gyro's channels for IIO),
 * its rate in Hz (0 if unknown), and the unit ("rad/s", "deg/s" or "input
 * unit"; a static string). Any output may be NULL. Since 0.2. */
GYRF_API gyrf_status gyrf_source_info(const gyrf_source *s, size_t *axes, double *rate_hz, const char **unit) GYRF_NOEXCEPT;

/* Read up to capacity samples, waiting up to timeout_ms (-1: forever) for the
 * first: t_s[0..count-1] and values[0..count*axes-1] (row-major). *count may
 * be 0 at timeout. Samples beyond capacity wait for the next call (nothing is
 * dropped). Errors: GYRF_E_INVALID_ARG, GYRF_E_IO (short read, device or port
 * gone). Since 0.2. */
GYRF_API gyrf_status gyrf_source_read(gyrf_source *s, double *t_s, double *values, size_t capacity, size_t *count,
                                      int timeout_ms) GYRF_NOEXCEPT;

/* Counters so far: gaps and lost samples (IIO timestamps; a bag: its stamp
 * grid's gaps and missing samples, refitted when samples came since the last
 * call), frames with a bad checksum and malformed lines (serial). Any output may be NULL. Since 0.2. */
GYRF_API gyrf_status gyrf_source_stats(const gyrf_source *s, uint64_t *gaps, uint64_t *lost,
                                       uint64_t *checksum_errors, uint64_t *malformed) GYRF_NOEXCEPT;

/* Detail of the handle's last error, or "". Never NULL. Since 0.2. */
GYRF_API const char *gyrf_source_last_error(const gyrf_source *s) GYRF_NOEXCEPT;

/* One IIO gyro found by gyrf_iio_list(). Size-versioned: set struct_size. */
typedef struct gyrf_iio_info {
    size_t struct_size;
    char id[32];          /* "iio:device0" */
    char name[64];        /* the driver's name, e.g. "mpu6050"; one of 64 bytes or more is cut to
                             60 and ends in "..." (open such a device by its number) */
    unsigned axes;        /* bit 0: x, bit 1: y, bit 2: z (in_anglvel_* present) */
    double rate_hz;       /* sampling_frequency, 0 if not exposed */
    char available[128];  /* sampling_frequency_available as listed, may be "" */
} gyrf_iio_info;

/* The IIO devices with gyro channels under sysfs_root (NULL: /sys/bus/iio/
 * devices), in id order: up to capacity into out (each out[i].struct_size
 * set by the caller), *count the number found (two-call idiom: out may be
 * NULL). Errors: GYRF_E_INVALID_ARG, GYRF_E_IO (sysfs_root missing or not a
 * folder); the detail in gyrf_source_open_error(). Thread-safe. Since 0.2. */
GYRF_API gyrf_status gyrf_iio_list(const char *sysfs_root, gyrf_iio_info *out, size_t capacity, size_t *count) GYRF_NOEXCEPT;

/* As gyrf_source_read, with the stamps in integer ns (a bag's header stamps
 * exactly; IIO's kernel stamps; serial: ns since open). For a bag, count 0
 * with gyrf_source_ended() true means the end: no more samples. Since 0.5. */
GYRF_API gyrf_status gyrf_source_read_ns(gyrf_source *s, int64_t *t_ns, double *values, size_t capacity,
                                         size_t *count, int timeout_ms) GYRF_NOEXCEPT;

/* Channel index (0 .. axes-1) of the values: its name ("gyro_x", "gyro_y",
 * "gyro_z", "accel_x", "accel_y", "accel_z"; an IIO device names its present
 * axes) and unit ("rad/s", "deg/s", "input unit", "m/s^2"); static or
 * handle-owned strings valid until the handle is closed. Either output may be
 * NULL. Errors: GYRF_E_INVALID_ARG (index out of range). Since 0.5. */
GYRF_API gyrf_status gyrf_source_channel(const gyrf_source *s, size_t index, const char **name, const char **unit) GYRF_NOEXCEPT;

/* *ended = 1 once a bag has handed out its last sample (then every read
 * gives count 0); always 0 for devices. Since 0.5. */
GYRF_API gyrf_status gyrf_source_ended(const gyrf_source *s, int *ended) GYRF_NOEXCEPT;

/* Stamps so far that went back (before the previous one) and that repeated
 * the previous one (bags; 0 for devices). Either output may be NULL.
 * Since 0.5. */
GYRF_API gyrf_status gyrf_source_stamp_stats(const gyrf_source *s, uint64_t *out_of_order, uint64_t *duplicates) GYRF_NOEXCEPT;

/* One topic of a bag, from gyrf_bag_topics(). Size-versioned: set struct_size. */
typedef struct gyrf_bag_topic {
    size_t struct_size;
    char name[256];     /* "/imu/data"; one of 256 bytes or more is cut to 252 and ends in "..." */
    char type[256];     /* as the bag spells it, e.g. "sensor_msgs/msg/Imu"; cut likewise */
    uint64_t messages;  /* exact count */
    int64_t first_ns;   /* receive times of the first and last message (ns since */
    int64_t last_ns;    /* the epoch); both 0 when the bag's index does not give them */
    int holds_imu;      /* 1: its type holds an IMU reading a "bag:" source can read */
    uint32_t device_id; /* since 0.12: a flight log's sensor id (PX4 device_id, ArduPilot
                           INS_GYR_ID ...), 0 when the file names none (in the struct's
                           former tail padding: its size is unchanged) */
} gyrf_bag_topic;

/* The topics of the bag at path (as for "bag:" URIs), in the bag's order: up
 * to capacity into out (each out[i].struct_size set by the caller), *count
 * the number of topics (two-call idiom: out may be NULL); *format (may be
 * NULL) the format's name, "MCAP", "ROS 1 bag" or "ROS 2 SQLite bag", "PX4
 * ULog", "ArduPilot DataFlash log" (static).
 * Reads the bag's index where it has one, else the whole file. Errors:
 * GYRF_E_INVALID_ARG, GYRF_E_IO (no such file), GYRF_E_BAD_DATA (not a bag, or
 * corrupt: the message names the file and offset), GYRF_E_UNSUPPORTED (a
 * format or compression this build lacks); the detail in
 * gyrf_source_open_error(). Thread-safe. Since 0.5. */
GYRF_API gyrf_status gyrf_bag_topics(const char *path, gyrf_bag_topic *out, size_t capacity, size_t *count,
                                     const char **format) GYRF_NOEXCEPT;

/* A parameter of the flight log at path as the log first holds it (a PX4
 * ULog's P messages of its definitions; "EKF2_PREDICT_US"; since 0.12 an
 * ArduPilot DataFlash log's first PARM of the name, "SCHED_LOOP_RATE"): *value and
 * *found = 1, or *found = 0 where the log has no such parameter or the file
 * holds none (a ROS bag). Errors: as gyrf_bag_topics; GYRF_E_INVALID_ARG
 * (NULL). Thread-safe. Since 0.11. */
GYRF_API gyrf_status gyrf_log_parameter(const char *path, const char *name, double *value, int *found) GYRF_NOEXCEPT;

/* The bag formats, one table: the name of row `index` (0, 1, ... up to the
 * first NULL: "mcap", "ros1", "ros2-sqlite", since 0.11 "ulog", since 0.12
 * "dataflash"), what messages call it ("MCAP", "ROS 1 bag", "ROS 2 SQLite
 * bag", "PX4 ULog", "ArduPilot DataFlash log";
 * gyrf_bag_topics' *format), and whether
 * this build reads it (1) or refuses it as GYRF_E_UNSUPPORTED (0; -1 past
 * the last row). Static strings. Thread-safe. Since 0.9. */
GYRF_API const char *gyrf_bag_format_name(int index) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_bag_format_description(int index) GYRF_NOEXCEPT;
GYRF_API int gyrf_bag_format_built(int index) GYRF_NOEXCEPT;

#define GYRF_BAG_NONE (-1)   /* gyrf_bag_probe: not a bag */
#define GYRF_BAG_FOLDER (-2) /* gyrf_bag_probe: a ROS 2 bag folder (metadata.yaml) */

/* What path is by its form, the library's one sniffer: *format a row of the
 * table above for a bag file (by its first 16 bytes; an empty file, a FIFO or
 * a device by its extension, never read), GYRF_BAG_FOLDER for a folder holding
 * metadata.yaml, GYRF_BAG_NONE for anything else (a missing path too; a text
 * recording). In every build, bag readers or not. Errors: GYRF_E_INVALID_ARG
 * (NULL). Thread-safe. Since 0.9. */
GYRF_API gyrf_status gyrf_bag_probe(const char *path, int *format) GYRF_NOEXCEPT;

/* What a bag source found its bag's index or summary contradicting, one
 * line each ('\n'-separated, no final newline), "" when nothing: a chunk the
 * index said lacked the topic but whose own index lists its messages (read
 * after all), and, once the topic has been read to its end, a count of
 * messages read that differs from the one the bag states ("FILE: the bag's
 * summary says 200 messages on /imu, 100 were read"). Devices: "". *text
 * stays valid until the next call on s or gyrf_source_close. Errors:
 * GYRF_E_INVALID_ARG (s or text NULL). Since 0.8. */
GYRF_API gyrf_status gyrf_source_notes(const gyrf_source *s, const char **text) GYRF_NOEXCEPT;

/* Close: an IIO device's buffer settings are restored. NULL is a no-op. Since 0.2. */
GYRF_API void gyrf_source_close(gyrf_source *s) GYRF_NOEXCEPT;

/* The serial protocols a "serial:" URI's proto= accepts: the name of protocol
 * index (0, 1, ... up to the first NULL; "witmotion", "vectornav", "ascii")
 * and one line describing it (static storage, for help text), NULL past the
 * last. Thread-safe. Since 0.4. */
GYRF_API const char *gyrf_protocol_name(int index) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_protocol_description(int index) GYRF_NOEXCEPT;

/* The sample grid of the stamps handed out so far (gyrf-time.h; the first
 * 2^23 of them): rate, jitter, late stamps, gaps and missing samples,
 * stalls; the same figures gyrf_stamp_grid_fit gives for those stamps. A
 * bag's gyrf_source_stats gaps and lost count from this grid too. Refits
 * when samples came since the last call: O(n log n), so call it at the end
 * or now and then, not per read. Errors: GYRF_E_INVALID_ARG (quality NULL or
 * struct_size too small), GYRF_E_NOT_ENOUGH_DATA (fewer than two stamps),
 * GYRF_E_BAD_DATA (stamps that go back, a rate change; detail in
 * gyrf_source_last_error). Since 0.7. */
GYRF_API gyrf_status gyrf_source_stamp_quality(const gyrf_source *s, gyrf_stamp_quality *quality) GYRF_NOEXCEPT;

/* The holes of that grid: up to capacity into out (indices count the
 * stamps handed out, from 0), *count the number of holes (two-call idiom:
 * out may be NULL). A bag whose type has header.seq (ROS 1) tells losses
 * (the counter jumps) from stalls (it runs on): hole.lost. Errors as
 * gyrf_source_stamp_quality (GYRF_E_INVALID_ARG: count NULL). Since 0.7. */
GYRF_API gyrf_status gyrf_source_stamp_holes(const gyrf_source *s, gyrf_stamp_hole *out, size_t capacity,
                                             size_t *count) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_SOURCE_H */
