/* gyrf-lot.h: a lot of IMUs judged together, as a fleet operator or an IMU
 * maker screens units: each unit's axis rows (from gyrf-imu.h or given),
 * limits read from a YAML file (docs/fleet.md "Limits"), a verdict per row,
 * and the lot's statistics per (sensor, axis, term) with the units that
 * stand out.
 *
 * Verdicts: fail when a term is beyond its limit (or the record is shorter
 * than min_hours); marginal when the term is within it but its 68 % interval
 * (an unresolved random walk: its upper bound) reaches past it; pass; "no
 * limits" without a limits file; error for a unit that failed. Lot
 * statistics, on log10 of the resolved values of the ok rows: the median and
 * the robust spread (1.4826 x the median absolute deviation); a value more
 * than k spreads from the median (k of its own 68 % half-interval where that
 * is the wider) is an outlier; groups of fewer than 8 values have no outlier
 * test.
 *
 * Thread-safety: a handle is used by one thread at a time.
 */
#ifndef GYRF_LOT_H
#define GYRF_LOT_H

#include <gyrf/gyrf-common.h>
#include <gyrf/gyrf-imu.h>

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gyrf_lot gyrf_lot;

/* Verdicts. Pinned values. */
typedef enum gyrf_lot_verdict {
    GYRF_LOT_PASS = 0,
    GYRF_LOT_MARGINAL = 1,
    GYRF_LOT_FAIL = 2,
    GYRF_LOT_NO_LIMITS = 3,
    GYRF_LOT_ERROR = 4
} gyrf_lot_verdict;

/* A term of a row: its value and 68 % interval [low, high]; resolved 0: not
 * resolved, [0, upper bound]. NaN value: not measured. */
typedef struct gyrf_lot_term {
    double value;
    double low;
    double high;
    int resolved;
} gyrf_lot_term;

/* One axis of one unit. Size-versioned: set struct_size = sizeof. */
typedef struct gyrf_lot_row {
    size_t struct_size;
    const char *unit;             /* the unit's name (copied; not NULL) */
    const char *axis;             /* the axis's name (copied; "" for a failed unit) */
    gyrf_imu_sensor sensor;
    int ok;                       /* 0: the unit failed, `reason` says why (its terms are not read) */
    const char *reason;           /* (copied; may be NULL) */
    double hours;                 /* the record's length */
    gyrf_lot_term noise_density;  /* SI, as gyrf-imu.h */
    gyrf_lot_term bias_instability;
    gyrf_lot_term random_walk;
} gyrf_lot_row;

/* Create / destroy (NULL is a no-op). Since 0.9. */
GYRF_API gyrf_status gyrf_lot_create(gyrf_lot **out) GYRF_NOEXCEPT;
GYRF_API void gyrf_lot_destroy(gyrf_lot *lot) GYRF_NOEXCEPT;

/* Read the limits file at path (YAML: gyroscope: and accelerometer: per term
 * a maximum or {min:, max:}, min_hours:, k_sigma:). Errors: GYRF_E_IO (cannot
 * read it), GYRF_E_INVALID_ARG (not YAML, an unknown key or term, a value
 * that is not a finite number >= 0, min > max: the message names the file,
 * the key and, where it can, the line); the lot's limits are as before on
 * error. Since 0.9. */
GYRF_API gyrf_status gyrf_lot_read_limits(gyrf_lot *lot, const char *path) GYRF_NOEXCEPT;

/* The same from the file's text (a program's own limits); name stands for
 * the file in messages ("limits"). Since 0.9. */
GYRF_API gyrf_status gyrf_lot_read_limits_text(gyrf_lot *lot, const char *yaml_text, const char *name) GYRF_NOEXCEPT;

/* The limit of a term ("noise_density", "bias_instability", "random_walk")
 * of a sensor: NaN where none. Errors: GYRF_E_INVALID_ARG. Since 0.9. */
GYRF_API gyrf_status gyrf_lot_limit(const gyrf_lot *lot, gyrf_imu_sensor sensor, const char *term, double *min,
                                    double *max) GYRF_NOEXCEPT;

/* Add a row / every axis of a characterisation as rows of unit `unit`.
 * Errors: GYRF_E_INVALID_ARG (NULL, struct_size too small). Since 0.9. */
GYRF_API gyrf_status gyrf_lot_add_row(gyrf_lot *lot, const gyrf_lot_row *row) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_lot_add_imu(gyrf_lot *lot, const char *unit, const gyrf_imu *imu) GYRF_NOEXCEPT;

/* A unit's Allan curve on one axis for the report (gyrf_lot_report): n taus
 * (s, finite, > 0) and deviations (SI; NaN where the unit has none at that
 * tau), copied. gyrf_lot_add_imu adds each axis's curve with its band and
 * model itself. Errors: GYRF_E_INVALID_ARG (NULL, a bad sensor or tau);
 * nothing is added on error. Since 0.11. */
GYRF_API gyrf_status gyrf_lot_add_curve(gyrf_lot *lot, const char *unit, const char *axis, gyrf_imu_sensor sensor,
                                        const double *tau, const double *dev, size_t n) GYRF_NOEXCEPT;

/* The lot's report page: one self-contained HTML file (UTF-8, style and
 * script inline, a Content Security Policy that lets it fetch nothing) with
 * the counts, a lot plot per sensor (every unit's curve, the outliers named
 * at their ends, the median, each limit's asymptote), a table of the rows
 * that sorts by a click on a column (outliers first, then fail, error,
 * marginal, pass), the lot statistics, and each unit's curves and terms
 * opened from its name. Numbers carry their exact value and the field of
 * gyrf batch's JSON table they show (data-json="rows.3.noise_density",
 * "lot.groups.0.median": rows in the order added). title NULL or "": "Lot
 * report: <n> units". Two-call idiom as gyrf_lot_text. Errors:
 * GYRF_E_INVALID_ARG (length NULL), GYRF_E_STATE (not judged since the last
 * change). Since 0.11. */
GYRF_API gyrf_status gyrf_lot_report(const gyrf_lot *lot, const char *title, char *out, size_t capacity,
                                     size_t *length) GYRF_NOEXCEPT;

/* Put the rows whose axis is called `name` in the group of sensor axis
 * `axis` ("x", "y", "z"), or keep them in a group of their own name ("").
 * Without a call for a name, the lot groups by gyrf_imu_axis_index()'s rule
 * (a bag's "gyro_x" and a text file's "gx_dps" are both x) and a name the
 * rule cannot read is a group of its own. The summary's groups name their
 * sensor axis and list the rows' own names ("channels"). Takes effect at the
 * next gyrf_lot_judge. Errors: GYRF_E_INVALID_ARG (NULL, another axis).
 * Since 0.11. */
GYRF_API gyrf_status gyrf_lot_map_axis(gyrf_lot *lot, const char *name, const char *axis) GYRF_NOEXCEPT;

/* Judge the rows: verdicts, lot statistics, outliers; k > 0 the outlier
 * rule's k, else the limits' k_sigma, else 4. Call again after adding rows.
 * Errors: GYRF_E_INVALID_ARG (k not finite). Since 0.9. */
GYRF_API gyrf_status gyrf_lot_judge(gyrf_lot *lot, double k) GYRF_NOEXCEPT;

/* Row `index`'s verdict and whether it is an outlier. Errors:
 * GYRF_E_INVALID_ARG (index out of range), GYRF_E_STATE (not judged since
 * the last row was added). Since 0.9. */
GYRF_API gyrf_status gyrf_lot_get_verdict(const gyrf_lot *lot, size_t index, gyrf_lot_verdict *verdict, int *outlier) GYRF_NOEXCEPT;

/* Texts of a row and of the lot. Pinned values. */
typedef enum gyrf_lot_text_key {
    GYRF_LOT_VERDICT_REASON = 0, /* why (each limit crossed, "; "-separated; a failed unit's reason) */
    GYRF_LOT_OUTLIER_TERMS = 1,  /* "random_walk(z=5.2) noise_density(z=-4.4)", "" when none */
    GYRF_LOT_SUMMARY_JSON = 2    /* the lot (index ignored): {"k_sigma", "groups": [{sensor, axis, channels, term, count,
                                    median, spread_log10, spread_factor, min, max, outlier_test, low_limit,
                                    high_limit}], "outliers": [{unit, axis, sensor, term, value, z}]} */
} gyrf_lot_text_key;

/* *length the text's length without the NUL; the text and a NUL are copied
 * into out when capacity > *length (two-call idiom). Errors as
 * gyrf_lot_get_verdict. Since 0.9. */
GYRF_API gyrf_status gyrf_lot_text(const gyrf_lot *lot, size_t index, gyrf_lot_text_key key, char *out, size_t capacity,
                                   size_t *length) GYRF_NOEXCEPT;

/* "pass", "marginal", "fail", "no limits", "error"; NULL for another value. Since 0.9. */
GYRF_API const char *gyrf_lot_verdict_name(gyrf_lot_verdict verdict) GYRF_NOEXCEPT;

/* The message of the handle's last failure; never NULL. Since 0.9. */
GYRF_API const char *gyrf_lot_last_error(const gyrf_lot *lot) GYRF_NOEXCEPT;

/* ---- The recordings of a lot ------------------------------------------
 * Where a lot's units are, as gyrf batch finds them: every recording below a
 * directory in name order (each regular file; a ROS 2 bag folder, holding
 * metadata.yaml, as one; hidden entries left out; a directory walked once by
 * its identity, so a symlink loop is said and not followed), the paths of a
 * list file (one per line, '#' comments and blank lines skipped, relative
 * paths from the list's folder; "-" standard input), or one recording. Each
 * file once, by its real path. A unit's name: its path below the directory
 * (or as listed) without ".gz" and then its extension. A handle is used by
 * one thread at a time. Since 0.10. */
typedef struct gyrf_lot_units gyrf_lot_units;

/* A new, empty list. Errors: GYRF_E_INVALID_ARG (NULL), GYRF_E_NO_MEMORY. */
GYRF_API gyrf_status gyrf_lot_units_create(gyrf_lot_units **out) GYRF_NOEXCEPT;
GYRF_API void gyrf_lot_units_destroy(gyrf_lot_units *u) GYRF_NOEXCEPT;

/* A file the walk must not take for a unit (the batch's table, journal,
 * summary or plot); it need not exist yet. Call before gyrf_lot_units_add. */
GYRF_API gyrf_status gyrf_lot_units_exclude(gyrf_lot_units *u, const char *path) GYRF_NOEXCEPT;

/* Adds the units of `input`: a directory (walked), else with as_recording 1
 * the one recording it is (even a missing one: it fails when read), else a
 * list file. Errors: GYRF_E_INVALID_ARG,
 * GYRF_E_IO (no such directory or list file, an unreadable directory),
 * GYRF_E_BAD_DATA (a list none of whose lines names an existing file: "a
 * recording itself is not a list"); the message in gyrf_lot_units_last_error. */
GYRF_API gyrf_status gyrf_lot_units_add(gyrf_lot_units *u, const char *input, int as_recording) GYRF_NOEXCEPT;

/* The number of units found so far, and unit i's path and name (valid until
 * the next add or destroy). Errors: GYRF_E_INVALID_ARG (i out of range). */
GYRF_API gyrf_status gyrf_lot_units_count(const gyrf_lot_units *u, size_t *count) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_lot_units_get(const gyrf_lot_units *u, size_t i, const char **path,
                                        const char **name) GYRF_NOEXCEPT;

/* What the walk said, one line each ('\n'-separated, "" for none): a
 * directory already walked (a symlink loop), a file found under two names.
 * Valid until the next add or destroy. */
GYRF_API gyrf_status gyrf_lot_units_notes(const gyrf_lot_units *u, const char **text) GYRF_NOEXCEPT;

GYRF_API const char *gyrf_lot_units_last_error(const gyrf_lot_units *u) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_LOT_H */
