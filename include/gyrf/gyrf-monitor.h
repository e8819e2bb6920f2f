/* gyrf-monitor.h: an IMU health monitor for running systems. Is this sensor
 * still the one its characterisation (gyrf-imu.h, `gyrf imu`'s JSON file)
 * describes?
 *
 * Per axis, after each window of data: the noise density N, the bias
 * instability B and the rate random walk K as the last hour (the sliding
 * horizon) shows them, with 95 % intervals; a verdict per term (consistent
 * with the baseline, degraded by a factor with its interval, or not yet
 * decidable) from a sequential test of the Allan variance at the term's
 * cluster time against its chi-squared (F) distribution, at the false-alarm
 * rate per hour of data asked; and faults that need no statistics: stuck
 * output, saturation, a bias step, a time line that stopped. The test, its
 * false-alarm and detection figures, and how to wire it beside an
 * estimator: docs/monitor.md.
 *
 * Only standstill data feed the noise tests: the caller says when the
 * vehicle moves (gyrf_monitor_set_moving: its own detector, e.g. the
 * estimator's), and a built-in detector leaves out windows whose
 * sample-to-sample variance on any axis, or an accelerometer axis's mean
 * step, is past motion_factor standard deviations of the baseline's (push
 * the accelerometer axes too: a turn moves gravity's projection; a gyro's
 * mean step alone is reported as a bias step).
 *
 * Use: gyrf_monitor_create (the terms) or gyrf_monitor_create_json (the
 * file's text), gyrf_monitor_push per sample (RT-safe: no allocation, lock
 * or I/O), then after each window (gyrf_monitor_windows grew)
 * gyrf_monitor_report per axis and gyrf_monitor_take_events.
 *
 * Thread-safety: a handle is used by one thread at a time (the one that
 * pushes); distinct handles are independent.
 */
#ifndef GYRF_MONITOR_H
#define GYRF_MONITOR_H

#include <gyrf/gyrf-common.h>

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gyrf_monitor gyrf_monitor;

/* The terms, as indices into the report's arrays. Pinned values. */
typedef enum gyrf_monitor_term {
    GYRF_MONITOR_N = 0, /* white noise density N, unit/sqrt(Hz) */
    GYRF_MONITOR_B = 1, /* bias instability B (IEEE 952; the ADEV floor is 0.664 B), unit */
    GYRF_MONITOR_K = 2  /* rate random walk K, unit/s/sqrt(Hz) (rad/s^2/sqrt(Hz) for a gyro) */
} gyrf_monitor_term;

typedef enum gyrf_monitor_verdict {
    GYRF_MONITOR_UNDECIDED = 0,  /* not yet decidable (or the term is not tested) */
    GYRF_MONITOR_CONSISTENT = 1, /* the data agree with the baseline */
    GYRF_MONITOR_DEGRADED = 2    /* the term grew: its factor in the report */
} gyrf_monitor_verdict;

/* Fault and flag bits of a window (gyrf_monitor_axis_report.faults). */
#define GYRF_MONITOR_STUCK 1u        /* a run of identical samples the quantisation does not explain */
#define GYRF_MONITOR_SATURATED 2u    /* samples at or past the full scale */
#define GYRF_MONITOR_BIAS_STEP 4u    /* the window's mean stepped from the last one's */
#define GYRF_MONITOR_TIME_STOPPED 8u /* a stamp not after the one before */
#define GYRF_MONITOR_MOTION 16u      /* not a fault: the window was motion, left out of the tests */
#define GYRF_MONITOR_GAP 32u         /* not a fault: samples were lost, the window left out */

/* One axis's baseline. Size-versioned: set struct_size. Units: the axis's
 * (rad/s for a gyro, m/s^2 for an accelerometer). */
typedef struct gyrf_monitor_axis {
    size_t struct_size;
    const char *name;             /* "gyro_x" (copied); may be NULL; a name starting "acc" is an
                                     accelerometer axis (its mean step means motion) */
    double noise_density;         /* N, > 0 */
    double bias_instability;      /* B; 0: not tested */
    double random_walk;           /* K; 0: not tested */
    double noise_density_rel;     /* the terms' relative standard errors (the baseline's own */
    double bias_instability_rel;  /* uncertainty, widening the test); 0: exact */
    double random_walk_rel;
    double full_scale;            /* |value| at which the sensor clips; 0: not checked */
    double resolution;            /* quantisation step; 0: learnt from the data (the smallest step seen) */
} gyrf_monitor_axis;

/* Settings. Size-versioned: set struct_size; 0 in a field: its default. */
typedef struct gyrf_monitor_config {
    size_t struct_size;
    double rate_hz;               /* the pushes' sample rate (create_json: 0 = the file's) */
    double false_alarms_per_hour; /* per term and axis, of data; default 0.01 (one per 100 h) */
    double window_s;              /* a report per window of data; default 1 s */
    double horizon_s;             /* the sliding horizon of the N and B tests; default 3600 s */
    double random_walk_horizon_s; /* the K test's (a random walk shows at long taus); default 21600 s */
    double motion_factor;         /* standard deviations that mean motion; default 10; < 0: never */
    double tolerance;             /* a term may grow by this factor and stay consistent (a change that
                                     small is no degradation); default 1.1, in [1, 10] */
} gyrf_monitor_config;

/* A monitor over n axes (each axes[i].struct_size set). Errors:
 * GYRF_E_INVALID_ARG (NULL, n 0, N not > 0, a rate, window or horizon out of
 * range: a window of at least two samples, a horizon of ten windows),
 * GYRF_E_NO_MEMORY; the detail in gyrf_monitor_open_error(). Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_create(gyrf_monitor **out, const gyrf_monitor_config *config,
                                         const gyrf_monitor_axis *axes, size_t n) GYRF_NOEXCEPT;

/* A monitor from the text of a `gyrf imu` JSON parameter file: its axes of
 * sensor ("gyroscope", "accelerometer"; NULL or "": every axis), N, B and K
 * with their 68 % intervals, and its measured Allan curve (the test's
 * reference where it is known better than the model). config may be NULL;
 * its rate_hz 0 takes the file's. A random walk the file holds as an upper
 * bound only is not tested. Errors: as gyrf_monitor_create; GYRF_E_BAD_DATA
 * (not such a file: the detail names the field). Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_create_json(gyrf_monitor **out, const gyrf_monitor_config *config,
                                              const char *json_text, const char *sensor) GYRF_NOEXCEPT;

/* Why the last create failed, or "". Thread-local, never NULL. Since 0.12. */
GYRF_API const char *gyrf_monitor_open_error(void) GYRF_NOEXCEPT;

/* Axes of the monitor, and axis i's name (handle-owned). Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_axes(const gyrf_monitor *m, size_t *axes) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_monitor_axis_name(const gyrf_monitor *m, size_t axis) GYRF_NOEXCEPT;

/* One sample of every axis (values[axes], the baseline's units) stamped
 * t_ns (any clock in ns; used for gaps and the time line). RT-safe: no
 * allocation, lock or I/O; the work of a window's end happens in the push
 * that completes it. Errors: GYRF_E_INVALID_ARG (NULL). Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_push(gyrf_monitor *m, int64_t t_ns, const double *values) GYRF_NOEXCEPT;

/* n samples at once: t_ns[n], values[n * axes] row by row. RT-safe. Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_push_block(gyrf_monitor *m, const int64_t *t_ns, const double *values,
                                             size_t n) GYRF_NOEXCEPT;

/* The caller's standstill detector: while moving is 1, samples are kept
 * out of the noise tests (faults are still checked). RT-safe. Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_set_moving(gyrf_monitor *m, int moving) GYRF_NOEXCEPT;

/* Windows completed so far, and the last one's end in s of data since the
 * first sample. Either output may be NULL. Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_windows(const gyrf_monitor *m, uint64_t *windows, double *end_s) GYRF_NOEXCEPT;

/* One axis after the last window. Size-versioned: set struct_size. */
typedef struct gyrf_monitor_axis_report {
    size_t struct_size;
    int verdict[3];             /* gyrf_monitor_verdict per term (gyrf_monitor_term) */
    double estimate[3];         /* N, B, K now: the baseline's times the factor */
    double low[3], high[3];     /* its 95 % interval */
    double factor[3];           /* the term over the baseline's: the change segment's when degraded,
                                   the horizon's otherwise */
    double factor_low[3], factor_high[3]; /* 95 % */
    double decidable_in_s[3];   /* data still needed for a verdict (0: decided; INFINITY: never at
                                   this horizon, or not tested) */
    double tau_s[3];            /* each test's cluster time (0: not tested) */
    uint64_t observations[3];   /* cluster pairs tested so far */
    unsigned faults;            /* GYRF_MONITOR_* bits of the window */
    size_t stuck_run;           /* identical samples that make a stuck output */
} gyrf_monitor_axis_report;

/* Axis i's report after the last window (zeros before the first).
 * Errors: GYRF_E_INVALID_ARG (NULL, axis out of range, struct_size). Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_report(const gyrf_monitor *m, size_t axis, gyrf_monitor_axis_report *out) GYRF_NOEXCEPT;

/* Event kinds. Pinned values. */
typedef enum gyrf_monitor_event_kind {
    GYRF_MONITOR_EVENT_VERDICT = 0,          /* a term's verdict changed (term, verdict, factor) */
    GYRF_MONITOR_EVENT_STUCK_START = 1,
    GYRF_MONITOR_EVENT_STUCK_END = 2,
    GYRF_MONITOR_EVENT_SATURATION_START = 3, /* value: the sample */
    GYRF_MONITOR_EVENT_SATURATION_END = 4,
    GYRF_MONITOR_EVENT_BIAS_STEP = 5,        /* value: the step, the axis's unit */
    GYRF_MONITOR_EVENT_TIME_STOPPED = 6,
    GYRF_MONITOR_EVENT_TIME_RESUMED = 7,
    GYRF_MONITOR_EVENT_MOTION_START = 8,
    GYRF_MONITOR_EVENT_MOTION_END = 9
} gyrf_monitor_event_kind;

typedef struct gyrf_monitor_event {
    double t_s;     /* s of data since the first sample */
    int axis;       /* -1: every axis (time line, motion) */
    int kind;       /* gyrf_monitor_event_kind */
    int term;       /* gyrf_monitor_term for a verdict, else -1 */
    int verdict;    /* the new gyrf_monitor_verdict */
    double value;   /* the factor (verdict), the sample (saturation), the step (bias step) */
} gyrf_monitor_event;

/* The events since the last call, oldest first, up to capacity (the rest
 * stay for the next call); *count the number copied, *dropped (may be
 * NULL) the events the handle's ring of 4096 lost. RT-safe. Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_take_events(gyrf_monitor *m, gyrf_monitor_event *out, size_t capacity,
                                              size_t *count, uint64_t *dropped) GYRF_NOEXCEPT;

/* The worst seen since create: 0 nothing, 1 a term degraded, 2 a fault;
 * *faults (may be NULL) the fault bits ever set. Since 0.12. */
GYRF_API gyrf_status gyrf_monitor_worst(const gyrf_monitor *m, int *worst, unsigned *faults) GYRF_NOEXCEPT;

/* The last error's detail on this handle, or "". Never NULL. Since 0.12. */
GYRF_API const char *gyrf_monitor_last_error(const gyrf_monitor *m) GYRF_NOEXCEPT;

/* NULL is a no-op. Since 0.12. */
GYRF_API void gyrf_monitor_destroy(gyrf_monitor *m) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_MONITOR_H */
