/* gyrf-allan.h: Allan-family stability statistics of a gyro record with
 * confidence intervals, IEEE Std 952 noise terms, and a streaming accumulator.
 *
 * Input: a rate series (gyro output, frequency-like, unit U/s of any angle unit U,
 * e.g. deg/s) or an angle series (integrated output, phase-like, unit U),
 * uniformly sampled every tau0 = 1/rate_hz seconds. Rate input is turned into
 * angle by x_0 = 0, x_{k+1} = x_k + (y_k - mean(y)) tau0 (compensated sum; the
 * mean removal changes no statistic and avoids cancellation with a large bias).
 * Deviations are in rate units U/s (TDEV: angle units U).
 *
 * Statistics (NIST SP 1065, section 5.2; N angle samples, m the averaging
 * factor, tau = m tau0):
 *   ADEV   non-overlapping Allan, count floor((N-1)/m) - 1
 *   OADEV  overlapping Allan, count N - 2m (the default)
 *   MDEV   modified Allan, count N - 3m + 1
 *   TDEV   time deviation tau/sqrt(3) MDEV (angle units)
 *   HDEV   non-overlapping Hadamard, count floor((N-1)/m) - 2
 *   OHDEV  overlapping Hadamard, count N - 3m
 *   TOTDEV total deviation (doubly reflected series), count N - 2
 *   MTOTDEV modified total deviation, no bias correction (SP 1065 section
 *          5.2.12): each 3m-point subsequence detrended by its half means,
 *          extended to 9m points by even reflection, MVAR's sum over 6m
 *          terms; count N - 3m + 1; cost O(N m) per tau
 *
 * Confidence intervals: chi-squared with the equivalent degrees of freedom of
 * Greenhall & Riley (2004), "Uncertainty of stability variances based on finite
 * differences" (ADEV, OADEV, MDEV, TDEV, HDEV, OHDEV), of NIST SP 1065 Table
 * 7 (TOTDEV) and Table 8 (MTOTDEV), for the power-law noise alpha (S_y ~ f^alpha, +2 white PM .. -2
 * random-walk FM) identified at each tau by the lag-1 autocorrelation method
 * (Riley & Greenhall 2004), or by the B1 ratio (Barnes 1969; SP 1065 section
 * 5.6) where fewer than 30 decimated points remain. Interval at level c:
 * [dev sqrt(edf / chi2_{(1+c)/2}), dev sqrt(edf / chi2_{(1-c)/2})].
 *
 * Thread-safety: handles are used by one thread at a time; distinct handles are
 * independent; stateless functions are thread-safe.
 */
#ifndef GYRF_ALLAN_H
#define GYRF_ALLAN_H

#include <gyrf/gyrf-common.h>

#ifdef __cplusplus
extern "C" {
#endif

/* An Allan analysis: settings and, after gyrf_allan_compute(), its result. */
typedef struct gyrf_allan gyrf_allan;
/* A streaming overlapping-ADEV accumulator at octave averaging factors. */
typedef struct gyrf_allan_stream gyrf_allan_stream;

/* Statistics. Pinned values. */
typedef enum gyrf_allan_stat {
    GYRF_ALLAN_OADEV = 0,
    GYRF_ALLAN_ADEV = 1,
    GYRF_ALLAN_MDEV = 2,
    GYRF_ALLAN_HDEV = 3,
    GYRF_ALLAN_OHDEV = 4,
    GYRF_ALLAN_TDEV = 5,
    GYRF_ALLAN_TOTDEV = 6,
    GYRF_ALLAN_MTOTDEV = 7 /* Since 0.4 */
} gyrf_allan_stat;

/* Name of a statistic ("oadev", "adev", "mdev", "hdev", "ohdev", "tdev",
 * "totdev", "mtotdev"), or NULL for an unknown value; the statistics are the
 * values 0, 1, 2, ... up to the first without a name. The reverse returns
 * GYRF_E_INVALID_ARG for an unknown name or NULL. One line describing it
 * (static storage, for help text), or NULL. Thread-safe. Since 0.4. */
GYRF_API const char *gyrf_allan_stat_name(gyrf_allan_stat stat) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_allan_stat_from_name(const char *name, gyrf_allan_stat *stat) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_allan_stat_description(gyrf_allan_stat stat) GYRF_NOEXCEPT;

/* Input kind. Pinned values. */
typedef enum gyrf_allan_input {
    GYRF_ALLAN_INPUT_RATE = 0,   /* rate (frequency-like): gyro output */
    GYRF_ALLAN_INPUT_ANGLE = 1   /* angle (phase-like): integrated output */
} gyrf_allan_input;

/* Averaging-factor sets. Pinned values. */
typedef enum gyrf_allan_taus {
    GYRF_ALLAN_TAUS_OCTAVE = 0,     /* m = 1, 2, 4, 8, ... */
    GYRF_ALLAN_TAUS_DECADE = 1,     /* m = 1, 2, 4, 10, 20, 40, 100, ... */
    GYRF_ALLAN_TAUS_ALL = 2,        /* every m */
    GYRF_ALLAN_TAUS_PER_DECADE = 3, /* GYRF_ALLAN_PARAM_POINTS_PER_DECADE log-spaced m, rounded, distinct */
    GYRF_ALLAN_TAUS_EXPLICIT = 4    /* the list given to gyrf_allan_set_taus() */
} gyrf_allan_taus;

/* Settings, set with gyrf_allan_set_param(). Pinned values. */
typedef enum gyrf_allan_param {
    GYRF_ALLAN_PARAM_STAT = 0,             /* gyrf_allan_stat; default OADEV */
    GYRF_ALLAN_PARAM_INPUT = 1,            /* gyrf_allan_input; default RATE */
    GYRF_ALLAN_PARAM_TAUS = 2,             /* gyrf_allan_taus; default OCTAVE */
    GYRF_ALLAN_PARAM_POINTS_PER_DECADE = 3,/* 1..1000; default 10 */
    GYRF_ALLAN_PARAM_CI_LEVEL = 4,         /* confidence level in (0, 1); default 0.683 */
    GYRF_ALLAN_PARAM_TAU_LIMIT = 5         /* longest tau of the OCTAVE/DECADE/ALL/PER_DECADE sets as a
                                              fraction of the record T = n / rate_hz, in (0, 0.5]; default
                                              0.1 (T/10, as Stable32: beyond it the EDF falls to a few
                                              units); 0.5: every tau the statistic allows. Explicit lists
                                              are not limited. Since 0.3 */
} gyrf_allan_param;

/* Noise terms (both methods) rest only on taus whose EDF is at least this:
 * a deviation with EDF 5 is known to about -22 %/+40 % (68 %). Taus below it
 * are still reported, never used for a term. Since 0.3. */
#define GYRF_ALLAN_TERM_MIN_EDF 5.0

/* Per-tau results, read with gyrf_allan_get_array(). Pinned values. */
typedef enum gyrf_allan_array {
    GYRF_ALLAN_AF = 0,          /* averaging factor m */
    GYRF_ALLAN_TAU = 1,         /* tau = m tau0, s */
    GYRF_ALLAN_DEV = 2,         /* deviation, U/s (TDEV: U) */
    GYRF_ALLAN_CI_LOW = 3,      /* confidence interval, same unit */
    GYRF_ALLAN_CI_HIGH = 4,
    GYRF_ALLAN_EDF = 5,         /* equivalent degrees of freedom */
    GYRF_ALLAN_COUNT = 6,       /* number of terms in the estimate */
    GYRF_ALLAN_ALPHA = 7,       /* identified noise exponent alpha (integer -2..2) */
    GYRF_ALLAN_SIMPLE_ERROR = 8,/* dev / sqrt(count): the simple error bar, not a CI */
    GYRF_ALLAN_SKIPPED_AF = 9,  /* requested m outside 1..(largest valid): not computed */
    GYRF_ALLAN_MODEL_DEV = 10   /* the fitted noise model's deviation at each tau (GYRF_NOISE_FIT), U/s. Since 0.3 */
} gyrf_allan_array;

/* IEEE Std 952-1997 Annex C noise terms of a rate gyro. Pinned values.
 * Units for a rate input in U/s (tau in s): Q in U, N in U/sqrt(s), B in U/s,
 * K in U/s/sqrt(s), R in U/s^2. For deg/s input: multiply N by 60 for deg/sqrt(h),
 * B by 3600 for deg/h, K by 3600^1.5 for deg/h/sqrt(h), R by 3600^2 for deg/h^2. */
typedef enum gyrf_noise_term {
    GYRF_NOISE_Q = 0, /* quantization noise */
    GYRF_NOISE_N = 1, /* angle random walk */
    GYRF_NOISE_B = 2, /* bias instability */
    GYRF_NOISE_K = 3, /* rate random walk */
    GYRF_NOISE_R = 4  /* rate ramp */
} gyrf_noise_term;

/* Name of a noise term ("Q", "N", "B", "K", "R"), or NULL for an unknown
 * value (enumerate from 0 as for the statistics). Thread-safe. Since 0.4. */
GYRF_API const char *gyrf_noise_term_name(gyrf_noise_term term) GYRF_NOEXCEPT;

/* How the noise terms are read off the Allan variance. Pinned values.
 * FIT: weighted least squares of the statistic's response to the terms; for
 *   the Allan family (OADEV, ADEV)
 *   sigma^2(tau) = 3Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2,
 *   for MDEV 3Q^2 tau0/tau^3 + N^2 (1 + tau0^2/tau^2)/(2 tau)
 *   + (2/pi)(27/16 ln3 - 2 ln2) B^2 + (11/40) K^2 tau + R^2 tau^2/2, for TDEV
 *   tau^2/3 times that, for HDEV and OHDEV 10Q^2/(3 tau^2) + N^2/tau
 *   + (4 ln2 - 3/2 ln3)/pi B^2 + K^2 tau/6 (a ramp cancels: R is not read,
 *   GYRF_E_NUMERICAL), for TOTDEV the Allan form with B^2 and K^2 shrunk by
 *   1 - a tau/T (a = 1/(3 ln2), 3/4; NIST SP 1065) and no R; none from
 *   MTOTDEV (without bias correction it is not MVAR even for white FM: ADEV /
 *   sqrt(2) at m = 1), GYRF_E_NUMERICAL. (Releases up to
 *   0.2 used the Allan form for every statistic, which put MDEV's N about
 *   sqrt(2) low.) All coefficients >= 0 (exact non-negative solution by enumerating
 *   active sets) and diagonal weights: each variance estimate has sd
 *   m (2/edf + e^2)^(1/2) around the model m (chi-squared with the point's EDF,
 *   plus a relative model discrepancy e set so that chi^2/dof = 1, 0 when the
 *   model fits within the sampling error); the model is iterated. The
 *   correlation of estimates at nearby taus enters the 1-sigma uncertainty
 *   (sandwich covariance), not the point estimate, so the fitted curve follows
 *   the data. Leading taus where the curve bends under the white-noise line (a
 *   sensor's internal low-pass filter) are left out; GYRF_FIT_TAU_MIN tells
 *   where the fit starts. See gyrf_allan_fit_get() and gyrf_allan_noise_bound().
 * SLOPES: each term's asymptote in the statistic (Allan family: slope -1,
 *   -1/2, 0, +1/2, +1) drawn through the point whose local log-log slope is
 *   closest to it (within 0.25), B through the minimum; uncertainty from that
 *   point's interval. A
 *   term whose slope does not occur is reported as 0 with status GYRF_E_NUMERICAL. */
typedef enum gyrf_noise_method {
    GYRF_NOISE_FIT = 0,
    GYRF_NOISE_SLOPES = 1
} gyrf_noise_method;

/* Create an analysis with default settings (OADEV, rate input, octave taus,
 * 68.3 %). Caller owns *out. Errors: GYRF_E_INVALID_ARG, GYRF_E_NO_MEMORY.
 * Since 0.1. */
GYRF_API gyrf_status gyrf_allan_create(gyrf_allan **out) GYRF_NOEXCEPT;

/* Free an analysis; NULL is a no-op. Since 0.1. */
GYRF_API void gyrf_allan_destroy(gyrf_allan *a) GYRF_NOEXCEPT;

/* Change one setting. Errors: GYRF_E_INVALID_ARG (unknown key, value out of
 * range); the setting is then unchanged. Since 0.1. */
GYRF_API gyrf_status gyrf_allan_set_param(gyrf_allan *a, gyrf_allan_param key, double value) GYRF_NOEXCEPT;

/* Averaging factors for GYRF_ALLAN_TAUS_EXPLICIT: n positive integers (copied).
 * Errors: GYRF_E_INVALID_ARG (NULL with n > 0, a value not a positive integer).
 * Since 0.1. */
GYRF_API gyrf_status gyrf_allan_set_taus(gyrf_allan *a, const double *m, size_t n) GYRF_NOEXCEPT;

/* Compute the statistic of x[0..n-1] sampled at rate_hz > 0 for the configured
 * averaging factors; factors too large for n are listed in
 * GYRF_ALLAN_SKIPPED_AF, not an error. The array is read, not kept. On error
 * the previous result is kept. Errors: GYRF_E_INVALID_ARG (NULL, rate_hz),
 * GYRF_E_BAD_DATA (non-finite sample, or one beyond +-1e150 where the
 * variances would overflow: the message names the index),
 * GYRF_E_NOT_ENOUGH_DATA (fewer than 3 samples, or no valid tau), GYRF_E_NO_MEMORY.
 * Cost O(n) per tau (TOTDEV and noise identification included); OADEV runs
 * eight consecutive factors per pass and, when the work exceeds about 1e9
 * terms (an all-tau analysis of a long record), on up to 3 threads that end
 * before the call returns. OADEV of 64 factors or more whose passes would
 * cost more than about 250 n terms (every tau, or a dense per-decade set;
 * any such set below 65536 samples) has all its sums at once by FFT
 * (O(n log n), two threads, about 8 (n + 2 m_max) + 200 m_max bytes of working memory),
 * each equal to the direct sum to 1e-9 relative; a factor whose estimated
 * error is larger is summed directly. Since 0.1. */
GYRF_API gyrf_status gyrf_allan_compute(gyrf_allan *a, const double *x, size_t n, double rate_hz) GYRF_NOEXCEPT;

/* Copy a per-tau result, two-call idiom (see gyrf-common.h). Errors:
 * GYRF_E_INVALID_ARG, GYRF_E_STATE (no result yet). Since 0.1. */
GYRF_API gyrf_status gyrf_allan_get_array(const gyrf_allan *a, gyrf_allan_array key, double *out,
                                          size_t capacity, size_t *count) GYRF_NOEXCEPT;

/* One IEEE 952 noise term of the last result (a rate input; each statistic
 * with its own response, see gyrf_noise_method) with its
 * 1-sigma uncertainty, units above. Errors: GYRF_E_INVALID_ARG, GYRF_E_STATE,
 * GYRF_E_NUMERICAL (the term cannot be read: see gyrf_noise_method; *value and
 * *sigma are then 0 and NaN). Since 0.1. */
GYRF_API gyrf_status gyrf_allan_noise(const gyrf_allan *a, gyrf_noise_method method, gyrf_noise_term term,
                                      double *value, double *sigma) GYRF_NOEXCEPT;

/* Last error message of the handle, never NULL. Since 0.1. */
GYRF_API const char *gyrf_allan_last_error(const gyrf_allan *a) GYRF_NOEXCEPT;

/* Figures of the last result's noise-term fit (GYRF_NOISE_FIT) and the
 * datasheet reading of bias instability. Pinned values. Since 0.3. */
typedef enum gyrf_allan_fit_key {
    GYRF_FIT_CHI2_PER_DOF = 0,     /* chi^2/dof with the EDF-based variances alone (1: fits within the error bars) */
    GYRF_FIT_DOF = 1,              /* fitted taus minus free terms */
    GYRF_FIT_MODEL_ERROR = 2,      /* relative model discrepancy e added to each variance's sd (0: none needed) */
    GYRF_FIT_MEDIAN_REL_ERROR = 3, /* median |model_dev/dev - 1| over the taus with EDF >= 10 */
    GYRF_FIT_WORST_RATIO = 4,      /* largest max(model_dev/dev, dev/model_dev) over those taus (>= 1) */
    GYRF_FIT_TAU_MIN = 5,          /* shortest tau the fit used, s */
    GYRF_FIT_TAU_MAX = 6,          /* longest tau the fit used, s */
    GYRF_FIT_BIAS_INSTABILITY = 7, /* datasheet bias instability: floor of the curve / 0.664, U/s
                                      (other statistics: / the root of their B response, MDEV 0.546,
                                      HDEV 0.598; TDEV: the floor of MDEV = TDEV sqrt(3)/tau) */
    GYRF_FIT_BIAS_INSTABILITY_TAU = 8,     /* tau of that floor, s */
    GYRF_FIT_BIAS_INSTABILITY_LOW = 9,     /* its interval (the point's CI / 0.664), U/s */
    GYRF_FIT_BIAS_INSTABILITY_HIGH = 10,
    GYRF_FIT_BIAS_INSTABILITY_RESOLVED = 11, /* 1: an interior floor; 0: none, the value is an upper bound */
    GYRF_FIT_BIAS_INSTABILITY_DIVISOR = 12   /* what the floor is divided by: the root of the statistic's flicker
                                                FM response, 0.664 (Allan family, TOTDEV), 0.546 (MDEV, and TDEV's
                                                floor of MDEV), 0.598 (HDEV); NaN where B is not read. Since 0.4 */
} gyrf_allan_fit_key;

/* One figure of the last result's fit. The floor is the first interior
 * minimum of the deviation among the taus with EDF >= 10 that is the lowest
 * point from half its tau to four times it (every tau when fewer than 3 are
 * that reliable). Errors: GYRF_E_INVALID_ARG (NULL, unknown key), GYRF_E_STATE
 * (no result yet). Since 0.3. */
GYRF_API gyrf_status gyrf_allan_fit_get(const gyrf_allan *a, gyrf_allan_fit_key key, double *value) GYRF_NOEXCEPT;

/* Whether the record resolves a fitted noise term: *resolved = 1 when the
 * 1-sigma interval of the squared term excludes 0 and the term is the largest
 * of the five at some fitted tau. Otherwise *resolved = 0 and *upper is an
 * upper bound on the term (sqrt(c + 2 sd(c)) of its square c, units of
 * gyrf_noise_term); *upper is NaN for a resolved term. Errors:
 * GYRF_E_INVALID_ARG, GYRF_E_STATE. Since 0.3. */
GYRF_API gyrf_status gyrf_allan_noise_bound(const gyrf_allan *a, gyrf_noise_term term, int *resolved, double *upper) GYRF_NOEXCEPT;

/* Equivalent degrees of freedom of statistic stat at averaging factor m for N
 * angle samples and noise exponent alpha (integer -2..2; Greenhall & Riley 2004,
 * or SP 1065 Table 7 for TOTDEV). Errors: GYRF_E_INVALID_ARG (NULL, m or N out of
 * range, alpha not an integer in -2..2 or invalid for the statistic).
 * Thread-safe. Since 0.1. */
GYRF_API gyrf_status gyrf_allan_edf(gyrf_allan_stat stat, int alpha, size_t m, size_t N, double *edf) GYRF_NOEXCEPT;

/* Chi-squared confidence interval of a deviation dev with edf degrees of freedom
 * at level in (0, 1). Errors: GYRF_E_INVALID_ARG. Thread-safe. Since 0.1. */
GYRF_API gyrf_status gyrf_allan_confidence(double dev, double edf, double level, double *low, double *high) GYRF_NOEXCEPT;

/* Create a streaming accumulator of octave-tau overlapping ADEV for a rate
 * input at rate_hz, for m = 1, 2, 4, ..., 2^(max_octave) (max_octave 0..40).
 * Memory: one ring buffer of 2^(max_octave+1) angle values shared by every
 * tau (8 bytes each), a block of 4096 and O(1) per tau: 16 MiB for max_octave = 20. Results
 * equal the batch OADEV of the same samples to about 1e-12 relative.
 * Errors: GYRF_E_INVALID_ARG, GYRF_E_NO_MEMORY. Since 0.1. */
GYRF_API gyrf_status gyrf_allan_stream_create(gyrf_allan_stream **out, double rate_hz, unsigned max_octave) GYRF_NOEXCEPT;

/* Free an accumulator; NULL is a no-op. Since 0.1. */
GYRF_API void gyrf_allan_stream_destroy(gyrf_allan_stream *s) GYRF_NOEXCEPT;

/* Add n rate samples. Errors: GYRF_E_INVALID_ARG (NULL), GYRF_E_BAD_DATA (a
 * non-finite sample: nothing of this block is added). Allocates nothing.
 * Since 0.1. */
GYRF_API gyrf_status gyrf_allan_stream_push(gyrf_allan_stream *s, const double *y, size_t n) GYRF_NOEXCEPT;

/* Current OADEV at the octave taus that have at least one term: tau (s), dev
 * (U/s) and count into caller arrays of the given capacity (any may be NULL);
 * *count the number of taus (two-call idiom). Errors: GYRF_E_INVALID_ARG.
 * Since 0.1. */
GYRF_API gyrf_status gyrf_allan_stream_result(const gyrf_allan_stream *s, double *tau, double *dev,
                                              double *terms, size_t capacity, size_t *count) GYRF_NOEXCEPT;

/* Turn the accumulator's current OADEV into a full result of the analysis
 * handle a, as if gyrf_allan_compute() had run on the samples pushed so far
 * with octave taus: every getter of a (arrays, intervals, noise terms, fit
 * figures) then reads it. The noise type at each tau, which the stream cannot
 * take from the data, is read from the local slope mu of the variance
 * (alpha = -mu - 1, rounded to -2..1; 2 where mu <= -1.75). a's settings are
 * not changed (its statistic is reported as OADEV of a rate input). Errors:
 * GYRF_E_INVALID_ARG, GYRF_E_NOT_ENOUGH_DATA (no tau has a term yet); a is
 * unchanged on error. Since 0.3. */
GYRF_API gyrf_status gyrf_allan_stream_analyze(const gyrf_allan_stream *s, gyrf_allan *a) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_ALLAN_H */
