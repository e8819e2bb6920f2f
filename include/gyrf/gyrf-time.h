/* gyrf-time.h: the sample grid behind a series of time stamps, as IMU
 * drivers, loggers and hosts write them: one sample rate, the holes where the
 * grid has no stamp (samples lost in transport, told apart from stalls of
 * the sensor by a sequence counter where there is one), and the stamps'
 * quality against the grid. Every reader of libgyrf (the bag source, the
 * gyrf tool, the Python and Octave bindings) takes its rate and gaps from
 * this one fit.
 *
 * Method (docs/bags.md, "Time stamps"): sensor or driver stamps (jitter,
 * late stamps the next ones catch up, clock drift, stalls, losses) take the
 * nearest index of a grid whose period is the median step refined by least
 * squares; host stamps of buffered bursts (over a fifth of the steps shorter
 * than half the long-lag period) are fitted by the latency floor, whose rise
 * marks a gap. The rate is the least-squares slope of the stamps on their
 * grid indices, holes taken out. Only a stamp that goes back, a series
 * spanning no time and a change of rate are refused; any other monotonic
 * series gets a grid, however irregular.
 *
 * Thread-safety: the functions are reentrant; the error text is per thread. */
#ifndef GYRF_TIME_H
#define GYRF_TIME_H

#include <gyrf/gyrf-common.h>

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The fit's figures. Size-versioned: set struct_size = sizeof before a call. */
typedef struct gyrf_stamp_quality {
    size_t struct_size;
    uint64_t samples;          /* stamps fitted */
    double rate_hz;            /* 1 / the least-squares period, Hz */
    double jitter_rms;         /* rms distance of the stamps from the grid, in periods */
    double jitter_max_s;       /* largest distance of a stamp from the grid, s */
    uint64_t late;             /* stamps over half a period later than the typical offset */
    double longest_step_s;     /* longest time between two consecutive stamps, s */
    uint64_t gaps;             /* holes with samples lost in transport */
    uint64_t missing;          /* samples lost in them (a counter's jumps exactly, where given) */
    uint64_t largest_gap;      /* samples lost in the largest gap */
    uint64_t largest_gap_index;/* 0-based index of the stamp just after it */
    uint64_t stalls;           /* holes where the counter shows nothing lost (the sensor paused) */
    uint64_t stall_periods;    /* grid periods in those holes */
    double longest_stall_s;    /* the longest of them, s */
    int bursts;                /* 1: host stamps of buffered bursts (latency-floor fit) */
    int sequence;              /* 1: a sequence counter told losses from stalls */
    uint64_t fault_index;      /* on GYRF_E_BAD_DATA: the 0-based stamp at fault */
} gyrf_stamp_quality;

/* One hole of the grid: `periods` grid periods with no stamp just before
 * stamp `index`, of which `lost` samples lost in transport (the rest: a
 * stall). */
typedef struct gyrf_stamp_hole {
    uint64_t index;
    uint64_t periods;
    uint64_t lost;
} gyrf_stamp_hole;

/* Fits the grid to n >= 2 stamps t_ns (ns, any origin; non-decreasing,
 * equal stamps allowed). seq (may be NULL): a message counter per stamp
 * (header.seq, a vendor frame counter); a jump of j > 1 is j - 1 samples
 * lost, a counter that goes back or repeats says nothing for that step.
 * quality: the figures (struct_size set). holes (may be NULL): up to
 * hole_capacity holes in stamp order; *hole_count (may be NULL) the number of
 * holes (two-call idiom). Errors: GYRF_E_INVALID_ARG (NULL t_ns or quality,
 * struct_size too small), GYRF_E_NOT_ENOUGH_DATA (n < 2), GYRF_E_BAD_DATA (a
 * stamp that goes back, all stamps equal, a change of rate: quality's
 * fault_index names the stamp and gyrf_stamp_grid_error() says why);
 * GYRF_E_NO_MEMORY. O(n log n) time, O(n) memory. Since 0.7. */
GYRF_API gyrf_status gyrf_stamp_grid_fit(const int64_t *t_ns, const uint64_t *seq, size_t n,
                                         gyrf_stamp_quality *quality, gyrf_stamp_hole *holes, size_t hole_capacity,
                                         size_t *hole_count) GYRF_NOEXCEPT;

/* As gyrf_stamp_grid_fit, for stamps in seconds (a text column; finite).
 * Since 0.7. */
GYRF_API gyrf_status gyrf_stamp_grid_fit_s(const double *t_s, const uint64_t *seq, size_t n,
                                           gyrf_stamp_quality *quality, gyrf_stamp_hole *holes, size_t hole_capacity,
                                           size_t *hole_count) GYRF_NOEXCEPT;

/* Why this thread's last gyrf_stamp_grid_fit* failed, or "". Never NULL. Since 0.7. */
GYRF_API const char *gyrf_stamp_grid_error(void) GYRF_NOEXCEPT;

/* quality as the JSON object every output of the project carries under
 * "stamps": {"gaps", "host_bursts", "jitter_max_s", "jitter_rms_periods",
 * "largest_gap_samples", "late_stamps", "longest_stall_s", "longest_step_s",
 * "missing_samples", "rate_hz", "sequence_counter", "stall_periods",
 * "stalls"} (keys in this order, numbers round-trip exact). *length the
 * text's length in bytes without the NUL; the text and a NUL are copied into
 * out when capacity > *length (two-call idiom: out may be NULL).
 * Errors: GYRF_E_INVALID_ARG (NULL quality or length, struct_size too small),
 * GYRF_E_NO_MEMORY. Thread-safe. Since 0.10. */
GYRF_API gyrf_status gyrf_stamp_quality_json(const gyrf_stamp_quality *quality, char *out, size_t capacity,
                                             size_t *length) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_TIME_H */
