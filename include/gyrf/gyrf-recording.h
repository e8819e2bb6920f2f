/* libgyrf — a text recording read whole: the columns of a static bench
 * recording, as every command of the gyrf tool and the Python binding read it.
 *
 * Formats: CSV, TSV, semicolon or whitespace separated (the first row's
 * separator: a comma, else a tab, else a semicolon, else white space); '#'
 * comment lines and blank lines anywhere; an optional preamble of `key,value`
 * lines (`key value` for white space) before the header, whose Fs, rate,
 * rate_hz, sample_rate or sampling_frequency entry (any case) gives the rate;
 * one optional header row (a row with a cell that is not a number); quoted
 * cells ("gx") lose their quotes; a UTF-8 byte-order mark is skipped; a row
 * may end in its separator; numbers as strtod reads them in the "C" locale
 * (decimal, exponent, hex floats), NaN and infinities refused; a gzip file
 * (by its magic) is inflated on the way, and one cut short is read to its
 * last complete line with a note (gyrf_recording_notes). "-" reads standard
 * input. Rows after the first data row of a regular file are parsed on
 * several threads, in file order.
 *
 * A bag (MCAP, ROS 1, ROS 2) is not a text recording: read it through the
 * bag: source (gyrf-source.h; gyrf_bag_probe tells one).
 *
 * Thread-safety: a handle is read-only after gyrf_recording_open; its
 * functions may be called from several threads at once. Errors: gyrf_status;
 * gyrf_recording_open_error() (the calling thread's) says why an open
 * failed, always naming the file and, for a fault in it, the line.
 * Since 0.10. */
#ifndef GYRF_RECORDING_H
#define GYRF_RECORDING_H

#include "gyrf-common.h"
#include "gyrf-time.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gyrf_recording gyrf_recording;

/* What to read. Set struct_size = sizeof(gyrf_recording_options); every
 * field after it zero (or NULL) means its default. */
typedef struct gyrf_recording_options {
    size_t struct_size;
    /* The gyro columns: NULL or "" for the first numeric column of the first
     * data row (not the time column); else a comma-separated list of 0-based
     * indices and header names, "gx,gy,gz" or "1,2,3". */
    const char *columns;
    /* The time column, seconds (one index or name); NULL or "" for none. With
     * it the rate and the gaps come from the sample grid of its stamps
     * (gyrf_recording_stamp_quality); stamps that go back or change rate
     * refuse the file. */
    const char *time_column;
    /* Accelerometer columns (a list as `columns`), read after the gyro ones
     * and flagged as such; NULL or "" for none. */
    const char *accel_columns;
    double scale;       /* multiplies the gyro columns; 0 means 1 */
    double accel_scale; /* multiplies the accelerometer columns; 0 means 1 */
    /* 1: refuse a FIFO, socket or device (a lot's unit must never block on a
     * writer); 0: read them as streams. */
    int regular_file_only;
} gyrf_recording_options;

/* Reads the recording at path ("-": standard input) as opts says (NULL: the
 * defaults). On success *out owns it; free with gyrf_recording_close(). On
 * failure *out is NULL and gyrf_recording_open_error() says why. Errors:
 * GYRF_E_INVALID_ARG (NULL out or path, struct_size too small, a scale not
 * finite, a column not in the file, an empty name in a list, a column that is
 * also the time column), GYRF_E_IO (no such file, permission, a folder; with
 * regular_file_only a FIFO or device), GYRF_E_BAD_DATA (an empty file, a
 * binary file, a row that is short or holds a cell that is not a finite
 * number, no data rows, a line over 1 MiB, corrupt gzip data, time stamps no
 * one-rate grid explains), GYRF_E_NO_MEMORY. Thread-safe. Since 0.10. */
GYRF_API gyrf_status gyrf_recording_open(gyrf_recording **out, const char *path,
                                         const gyrf_recording_options *opts) GYRF_NOEXCEPT;

/* The message of the calling thread's last failed gyrf_recording_open ("" if
 * none), e.g. `data.csv:1234: not a number: "1.2.3"`. Since 0.10. */
GYRF_API const char *gyrf_recording_open_error(void) GYRF_NOEXCEPT;

/* Rows (samples per column), columns read (gyro then accelerometer), the
 * preamble's rate in Hz (0 when it has none), and whether it has a time
 * column (1) or not (0). Any output may be NULL. Errors: GYRF_E_INVALID_ARG.
 * Since 0.10. */
GYRF_API gyrf_status gyrf_recording_info(const gyrf_recording *r, size_t *rows, size_t *columns, double *rate_hz,
                                         int *has_time) GYRF_NOEXCEPT;

/* Column k (k < columns): its name (the header's, else "column N"), whether
 * it is an accelerometer column (1) or a gyro one (0), and its rows() scaled
 * values. Pointers stay valid until gyrf_recording_close. Any output may be
 * NULL. Errors: GYRF_E_INVALID_ARG (k out of range). Since 0.10. */
GYRF_API gyrf_status gyrf_recording_column(const gyrf_recording *r, size_t k, const char **name, int *accel,
                                           const double **values) GYRF_NOEXCEPT;

/* The time column's rows() stamps in seconds as written (*t_s NULL without
 * one) and its name ("" without one). Valid until gyrf_recording_close.
 * Since 0.10. */
GYRF_API gyrf_status gyrf_recording_time(const gyrf_recording *r, const double **t_s, const char **name) GYRF_NOEXCEPT;

/* The 1-based line of the file that sample `row` came from (for messages
 * that place a sample). Errors: GYRF_E_INVALID_ARG (row >= rows). Since 0.10. */
GYRF_API gyrf_status gyrf_recording_line(const gyrf_recording *r, size_t row, size_t *line) GYRF_NOEXCEPT;

/* Preamble entry i in file order: key and value as written (a key given twice
 * keeps its place and its last value). Errors: GYRF_E_INVALID_ARG (i past the
 * last; 0 entries when the file has none). Since 0.10. */
GYRF_API gyrf_status gyrf_recording_preamble(const gyrf_recording *r, size_t i, const char **key,
                                             const char **value) GYRF_NOEXCEPT;

/* Cell i of the header row (unquoted, trimmed); *count (may be NULL) the
 * cells in it, 0 when the file has none. name may be NULL (to ask the count).
 * Errors: GYRF_E_INVALID_ARG (name asked with i past the last). Since 0.10. */
GYRF_API gyrf_status gyrf_recording_header(const gyrf_recording *r, size_t i, const char **name,
                                           size_t *count) GYRF_NOEXCEPT;

/* The sample grid of the time column's stamps, fitted when the file was read
 * (the figures gyrf_stamp_grid_fit_s gives for them): quality (struct_size
 * set by the caller) and up to hole_capacity holes (may be NULL), *hole_count
 * (may be NULL) the number of holes (two-call idiom). Errors:
 * GYRF_E_INVALID_ARG, GYRF_E_NOT_ENOUGH_DATA (no time column, or one stamp).
 * Since 0.10. */
GYRF_API gyrf_status gyrf_recording_stamp_quality(const gyrf_recording *r, gyrf_stamp_quality *quality,
                                                  gyrf_stamp_hole *holes, size_t hole_capacity,
                                                  size_t *hole_count) GYRF_NOEXCEPT;

/* Warnings about what was read, '\n'-separated, "" when none: a gzip stream
 * cut short ("FILE: the gzip data end early after line N (a recording cut
 * short?); read up to the last complete line"). Valid until close. Since 0.10. */
GYRF_API gyrf_status gyrf_recording_notes(const gyrf_recording *r, const char **text) GYRF_NOEXCEPT;

/* Frees r; NULL is a no-op. Since 0.10. */
GYRF_API void gyrf_recording_close(gyrf_recording *r) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_RECORDING_H */
