/* gyrf-imu.h: a static IMU recording characterised for an estimator, and the
 * parameter files that carry the result (Kalibr, OpenVINS, VINS, MATLAB
 * imuSensor, ORB-SLAM3, Basalt, a JSON summary).
 *
 * Each axis (gyro in deg/s or rad/s, accelerometer in m/s^2) gets its
 * overlapping Allan deviation at octave taus with 68 % intervals, the
 * weighted IEEE Std 952 fit (gyrf-allan.h), and in SI units: the noise
 * density N, the bias random walk K and the bias instability, each with its
 * 1-sigma or, where the record does not resolve it, its upper bound; the
 * hours a record needs for K within +-20 %; and, unless turned off, the
 * closed-loop check (a record simulated from the fitted terms at the data's
 * rate and length, its curve compared with the data's). Single-valued fields
 * of the files take the worst (largest) axis or the mean; every written
 * noise value can be inflated by a factor >= 1. Conventions, units and the
 * sources of each format's discretisation: docs/imu-params.md.
 *
 * Use: gyrf_imu_create, gyrf_imu_set_record (rate, stamps, provenance),
 * gyrf_imu_add_axis per axis, then read the results or write a format into
 * a buffer with gyrf_imu_write. The samples are not kept.
 *
 * Thread-safety: a handle is used by one thread at a time; distinct handles
 * are independent; the format enumeration is thread-safe.
 */
#ifndef GYRF_IMU_H
#define GYRF_IMU_H

#include <gyrf/gyrf-common.h>
#include <gyrf/gyrf-time.h>

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* An IMU characterisation: settings, the record, the axes analysed. */
typedef struct gyrf_imu gyrf_imu;

/* Unit of an axis's samples. Pinned values. */
typedef enum gyrf_imu_unit {
    GYRF_IMU_DEG_S = 0, /* a gyro in deg/s */
    GYRF_IMU_RAD_S = 1, /* a gyro in rad/s */
    GYRF_IMU_M_S2 = 2   /* an accelerometer in m/s^2 */
} gyrf_imu_unit;

/* Which axis a single-valued field takes. Pinned values. */
typedef enum gyrf_imu_choice {
    GYRF_IMU_WORST = 0, /* the largest axis (an unresolved axis by its upper bound) */
    GYRF_IMU_MEAN = 1   /* the mean of the axes; its sigma the root of the summed variances over n */
} gyrf_imu_choice;

typedef enum gyrf_imu_sensor { GYRF_IMU_GYROSCOPE = 0, GYRF_IMU_ACCELEROMETER = 1 } gyrf_imu_sensor;
typedef enum gyrf_imu_term {
    GYRF_IMU_NOISE_DENSITY = 0, /* N: rad/s/sqrt(Hz), m/s^2/sqrt(Hz) */
    GYRF_IMU_RANDOM_WALK = 1    /* K: rad/s^2/sqrt(Hz), m/s^3/sqrt(Hz) */
} gyrf_imu_term;

/* Settings, set with gyrf_imu_set_param(). Pinned values. */
typedef enum gyrf_imu_param {
    GYRF_IMU_PARAM_CHOICE = 0,      /* gyrf_imu_choice of the written single-valued fields; default WORST */
    GYRF_IMU_PARAM_INFLATE = 1,     /* every written noise value x this; finite, >= 1; default 1 (the files say so) */
    GYRF_IMU_PARAM_SEED = 2,        /* the closed loop's seed, an integer in [0, 2^53]; axis i uses seed + 1000003 i;
                                       default 1 */
    GYRF_IMU_PARAM_CLOSED_LOOP = 3, /* 1: run the closed-loop check per axis (about the analysis's cost again); 0: not;
                                       default 1 */
    GYRF_IMU_PARAM_PX4_PREDICT_US = 4,     /* PX4 EKF2_PREDICT_US the "px4" file converts at, us, 1000..20000;
                                              default 10000 (PX4's default). Since 0.11 */
    GYRF_IMU_PARAM_ARDUPILOT_LOOP_HZ = 5,  /* ArduPilot's main loop rate (SCHED_LOOP_RATE) the "ardupilot" file
                                              converts at, Hz, 50..2000; default 400 (ArduCopter's). Since 0.11 */
    GYRF_IMU_PARAM_FROM_LOG = 6            /* bit 0: the PX4 value came from the recording's log, bit 1: the
                                              ArduPilot one did (the files say where the step came from); default 0.
                                              Since 0.11 */
} gyrf_imu_param;

/* The record the axes come from. Size-versioned: set struct_size = sizeof. */
typedef struct gyrf_imu_record {
    size_t struct_size;
    const char *file;        /* names the record in the files' provenance (copied; NULL: "") */
    const char *topic;       /* a bag's IMU topic for the files' rostopic (copied; NULL or "": none) */
    double rate_hz;          /* the samples' rate, Hz: finite, > 0 */
    int rate_from_stamps;    /* 1: rate_hz is the stamps' (then sensor_rate_hz is checked against it) */
    double sensor_rate_hz;   /* the rate the sensor is said to run at, Hz (0: not given); a stamp rate
                                that differs by over 1 % is a warning (a decimated record's densities
                                are sqrt(ratio) too high) */
    const gyrf_stamp_quality *stamps; /* the stamps' grid (copied; NULL: none): its gaps are a warning,
                                         its figures the JSON's "stamps" */
    uint64_t stamps_back;     /* stamps that went back, and that repeated the previous one: a warning */
    uint64_t stamps_repeated;
} gyrf_imu_record;

/* A fitted term in SI: value with its 1-sigma, or, resolved 0, the fit's
 * value and an upper bound (2 sigma) on it. */
typedef struct gyrf_imu_estimate {
    double value;
    double sigma;    /* NaN when the statistic does not read the term */
    double upper;    /* NaN when resolved */
    int resolved;
} gyrf_imu_estimate;

/* One axis's result. Size-versioned: set struct_size = sizeof. */
typedef struct gyrf_imu_axis {
    size_t struct_size;
    char name[128];              /* as added; a longer one cut to 124 bytes and "..." */
    gyrf_imu_unit unit;
    int accelerometer;           /* 1: an accelerometer axis (SI unit m/s^2 based), 0: a gyro (rad/s based) */
    double to_si;                /* the factor from the input unit to SI (pi/180 for deg/s) */
    gyrf_imu_estimate noise_density;  /* N */
    gyrf_imu_estimate random_walk;    /* K */
    gyrf_imu_estimate b_coefficient;  /* the fit's flicker coefficient B, rad/s or m/s^2 */
    double bias_instability;     /* the Allan floor / 0.664, rad/s or m/s^2 (an upper bound when not resolved) */
    double bias_instability_low; /* its 68 % interval */
    double bias_instability_high;
    double bias_instability_tau; /* tau of the floor, s */
    int bias_instability_resolved;
    double fit_median_rel_error, fit_worst_ratio, fit_chi2_per_dof, fit_tau_min, fit_tau_max; /* gyrf_allan_fit_get's */
    double loop_median_rel_error; /* closed loop: median |sim/dev - 1| over the fitted taus with EDF >= 10 (NaN: none) */
    double loop_worst_ratio;      /* largest max(sim/dev, dev/sim) there */
    double loop_inside_ci;        /* fraction of the simulated points inside the data's 68 % interval */
    uint64_t loop_points;         /* points compared (0: no closed loop) */
    double hours_for_random_walk_20pct; /* record hours for K within +-20 %: NaN long enough (or, with the
                                           bound flag, "longer than this record"), +inf out of reach */
    int hours_is_lower_bound;     /* 1: K unresolved, the hours a lower bound */
} gyrf_imu_axis;

/* Per-tau arrays of an axis, read with gyrf_imu_axis_array(). Deviations in
 * SI (rad/s, m/s^2). Pinned values. */
typedef enum gyrf_imu_array {
    GYRF_IMU_TAU = 0,          /* s */
    GYRF_IMU_DEV = 1,          /* overlapping Allan deviation */
    GYRF_IMU_CI_LOW = 2,       /* its 68 % interval */
    GYRF_IMU_CI_HIGH = 3,
    GYRF_IMU_EDF = 4,          /* equivalent degrees of freedom */
    GYRF_IMU_MODEL_DEV = 5,    /* the fitted model's deviation */
    GYRF_IMU_SIMULATED_DEV = 6 /* the closed loop's (NaN where it has none; empty without the check) */
} gyrf_imu_array;

/* A single-valued field. Size-versioned: set struct_size = sizeof. */
typedef struct gyrf_imu_value {
    size_t struct_size;
    double value;     /* SI, not inflated; NaN when the sensor has no axis */
    double sigma;     /* NaN when not resolved */
    int resolved;     /* 0: value rests on an upper bound */
    char from[256];   /* the axis's name, or "mean of x y z"; cut with "..." */
} gyrf_imu_value;

/* Create with the defaults above / destroy (NULL is a no-op). Errors:
 * GYRF_E_INVALID_ARG (out NULL), GYRF_E_NO_MEMORY. Since 0.9. */
GYRF_API gyrf_status gyrf_imu_create(gyrf_imu **out) GYRF_NOEXCEPT;
GYRF_API void gyrf_imu_destroy(gyrf_imu *h) GYRF_NOEXCEPT;

/* Set one setting. SEED and CLOSED_LOOP act on the axes added after the call;
 * CHOICE and INFLATE on what is read or written after it. Errors:
 * GYRF_E_INVALID_ARG (unknown key, value out of range: the message says which).
 * Since 0.9. */
GYRF_API gyrf_status gyrf_imu_set_param(gyrf_imu *h, gyrf_imu_param key, double value) GYRF_NOEXCEPT;

/* Set the record, before the first axis (GYRF_E_STATE after it). Errors:
 * GYRF_E_INVALID_ARG (record NULL, struct_size too small, rate_hz not finite
 * and > 0, sensor_rate_hz negative or not finite). Since 0.9. */
GYRF_API gyrf_status gyrf_imu_set_record(gyrf_imu *h, const gyrf_imu_record *record) GYRF_NOEXCEPT;

/* Characterise one axis of n samples x (unit `unit`, at the record's rate)
 * and keep its result; name (not NULL) labels it in the files. Every axis
 * has the record's n. Errors: GYRF_E_STATE (no record), GYRF_E_INVALID_ARG
 * (NULL, unknown unit, n differing from the axes before),
 * GYRF_E_NOT_ENOUGH_DATA (too short for an Allan curve), GYRF_E_BAD_DATA (a
 * sample not finite: "sample i ..."), GYRF_E_NO_MEMORY; the handle is as
 * before on error. O(n log n) time, O(n) memory. Since 0.9. */
GYRF_API gyrf_status gyrf_imu_add_axis(gyrf_imu *h, const char *name, gyrf_imu_unit unit, const double *x, size_t n) GYRF_NOEXCEPT;

/* The number of axes added. Errors: GYRF_E_INVALID_ARG. Since 0.9. */
GYRF_API gyrf_status gyrf_imu_axis_count(const gyrf_imu *h, size_t *count) GYRF_NOEXCEPT;

/* Axis `index` (in the order added). Errors: GYRF_E_INVALID_ARG (NULL,
 * struct_size too small, index out of range). Since 0.9. */
GYRF_API gyrf_status gyrf_imu_get_axis(const gyrf_imu *h, size_t index, gyrf_imu_axis *out) GYRF_NOEXCEPT;

/* An axis's per-tau array: *count its length; copied into out when capacity
 * >= *count (two-call idiom). Errors: GYRF_E_INVALID_ARG. Since 0.9. */
GYRF_API gyrf_status gyrf_imu_axis_array(const gyrf_imu *h, size_t index, gyrf_imu_array key, double *out,
                                         size_t capacity, size_t *count) GYRF_NOEXCEPT;

/* The single-valued field of `term` over the `sensor`'s axes by `choice`
 * (the setting CHOICE is what the files take). Errors: GYRF_E_INVALID_ARG.
 * Since 0.9. */
GYRF_API gyrf_status gyrf_imu_chosen(const gyrf_imu *h, gyrf_imu_sensor sensor, gyrf_imu_term term,
                                     gyrf_imu_choice choice, gyrf_imu_value *out) GYRF_NOEXCEPT;

/* The warnings the files carry, one per line ('\n'-separated, no final
 * newline; "" for none): gaps and stamps going back, the sensor's rate
 * against the stamps', a poor closed loop, an unresolved K. *length the
 * text's length in bytes without the NUL; the text and a NUL are copied into
 * out when capacity > *length (two-call idiom: out may be NULL). Errors:
 * GYRF_E_INVALID_ARG. Since 0.9. */
GYRF_API gyrf_status gyrf_imu_warnings(const gyrf_imu *h, char *out, size_t capacity, size_t *length) GYRF_NOEXCEPT;

/* The output formats, by row 0, 1, ... up to the first NULL name: the name
 * gyrf_imu_write takes ("kalibr", "openvins", "vins", "matlab", "json",
 * "orbslam3", "basalt", and since 0.11 "px4": a QGroundControl parameter
 * file with EKF2_GYR_NOISE, EKF2_ACC_NOISE, EKF2_GYR_B_NOISE,
 * EKF2_ACC_B_NOISE; "ardupilot": a .parm with EK3_GYRO_P_NSE, EK3_ACC_P_NSE,
 * EK3_GBIAS_P_NSE, EK3_ABIAS_P_NSE; both converted at the filter's step,
 * docs/imu-params.md), one line describing it, and the file name the gyrf
 * tool writes it to ("imu.yaml", ...). Static strings; NULL past the last
 * row. Thread-safe. Since 0.9. */
GYRF_API const char *gyrf_imu_format_name(int index) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_imu_format_description(int index) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_imu_format_file_name(int index) GYRF_NOEXCEPT;

/* The text of format `format` (a name above) for the axes so far: *length its
 * length in bytes without the NUL; the text and a NUL are copied into out
 * when capacity > *length (two-call idiom: out may be NULL). Numbers are
 * written the same in every locale. Errors: GYRF_E_INVALID_ARG (unknown
 * format: the message lists the names), GYRF_E_STATE (no gyro axis yet).
 * Since 0.9. */
GYRF_API gyrf_status gyrf_imu_write(const gyrf_imu *h, const char *format, char *out, size_t capacity,
                                    size_t *length) GYRF_NOEXCEPT;

/* A report page of the axes so far: one self-contained HTML file (UTF-8; its
 * style and script inline; a Content Security Policy that lets it fetch
 * nothing, so it opens offline from a file) holding the record, the warnings,
 * the Allan plots as inline SVG (one per sensor: x, y, z in red, green, blue,
 * measured over its 68 % band, model dashed, closed loop dotted, N and K
 * marked where they are read), per axis the terms with their intervals and
 * verdicts, the values written and every parameter file of the format table
 * ready to copy. Every number carries its exact value and the field of the
 * "json" format it shows (data-value, data-json="axes.0.noise_density.value").
 * title: the page's heading (NULL or "": "IMU noise report: <file name>").
 * *length the text's length without the NUL; the text and a NUL are copied
 * into out when capacity > *length (two-call idiom: out may be NULL; the page
 * is made afresh each call, a few milliseconds). Errors: GYRF_E_INVALID_ARG
 * (length NULL), GYRF_E_STATE (no gyro axis yet). Since 0.11. */
GYRF_API gyrf_status gyrf_imu_report(const gyrf_imu *h, const char *title, char *out, size_t capacity,
                                     size_t *length) GYRF_NOEXCEPT;

/* Which axis of `sensor` a channel's name names: 0, 1, 2 for x, y, z, or -1
 * when the name does not name one unambiguously (NULL included). The name is
 * cut into words at characters that are not letters or digits and at
 * lower-to-upper case changes; a word names an axis when it is the letter
 * alone ("gyro_x", "angular_velocity.x", "GyX") or the letter after or before
 * a prefix of the sensor (gyro: g gy gyr gyro w omega rate angvel; accel: a
 * ac acc accel f acceleration linacc; "gx_dps", "xgyro", "ax_g", "accz").
 * Letters standing alone outrank letters inside words; two different letters
 * of the ranking kind, or none, give -1. The lot statistics (gyrf-lot.h) and
 * the tool's plots use this rule. Thread-safe. Since 0.11. */
GYRF_API int gyrf_imu_axis_index(const char *name, gyrf_imu_sensor sensor) GYRF_NOEXCEPT;

/* The message of the handle's last failure ("" for none); never NULL; valid
 * until the next call on h. Since 0.9. */
GYRF_API const char *gyrf_imu_last_error(const gyrf_imu *h) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_IMU_H */
