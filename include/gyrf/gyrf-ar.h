/* gyrf-ar.h: autoregressive (AR) drift-model identification, the companion
 * state-space form, and the exact Kalman filter of that model.
 *
 * The drift model (method paper: Gao and Xie, "Application of RPF in MEMS gyro
 * random drift filtering", eq. 11-13, sign convention of its eq. 11):
 *
 *     z_k = a_1 z_{k-1} + ... + a_p z_{k-p} + w_k,   w_k ~ N(0, var_w)
 *     y_k = z_k + v_k,                               v_k ~ N(0, var_v)
 *
 * y_k is the pre-treated gyro output (mean or trend removed), in the caller's
 * unit (deg/s, rad/s, counts: any); var_w and var_v are in that unit squared.
 *
 * Identification runs, in this order, each step reported in the result:
 *  1. validation: every sample finite (else GYRF_E_BAD_DATA naming the index);
 *  2. outlier detection: Hampel identifier, |x_i - med_i| > t * 1.4826 * MAD_i over
 *     a window of 2h+1 samples centred on i (h = 0: the whole series); flagged,
 *     replaced by med_i, or made an error, as configured;
 *  3. detrending: remove the mean (default), a least-squares line, or nothing;
 *  4. stationarity: augmented Dickey-Fuller test, regression with constant, lag
 *     chosen by AIC over 0..ceil(12 (n/100)^(1/4)) on a common sample, p-value
 *     from MacKinnon (1994) response surfaces (the same procedure as statsmodels'
 *     adfuller(x, regression="c", autolag="AIC"));
 *  5. normality: Jarque-Bera JB = n/6 (S^2 + (K-3)^2/4), chi-squared(2) p-value,
 *     of the pre-treated series and of the model residuals;
 *  6. AR fit by the chosen estimator, for a fixed order or for every order
 *     1..max_order with selection by
 *         AIC = -2 lnL + 2 k,   BIC = -2 lnL + k ln(m),
 *     k = p + 1 free parameters (p + 2 for ML: a, var_w, var_v), m the number of
 *     observations the likelihood uses, lnL the Gaussian log-likelihood:
 *       - Yule-Walker, Burg: lnL = -m/2 (ln(2 pi var_w) + 1), m = n;
 *       - least squares: same form on the m = n - max_order observations that
 *         every candidate order shares (so criteria are comparable); the final
 *         model is refitted on n - p observations;
 *       - ML: the exact Kalman-filter innovation log-likelihood, m = n;
 *  7. diagnostics: Ljung-Box Q = m(m+2) sum_{k=1..h} r_k^2/(m-k) of the residuals
 *     (one-step innovations standardised by their KF variance for ML), p-value
 *     from chi-squared(h - p); characteristic-root moduli (eigenvalues of the
 *     companion matrix) and stationarity (all moduli < 1). A non-stationary fit is
 *     reported (GYRF_AR_STATIONARY = 0), not an error.
 *
 * Estimators:
 *  - Yule-Walker: biased (1/n) autocovariance, Levinson-Durbin recursion;
 *    var_w = r_0 - sum a_i r_i.
 *  - Burg: forward/backward lattice; var_w as in statsmodels' pacf_burg
 *    (Brockwell & Davis 2016, section 5.1.2).
 *  - Least squares: conditional ordinary least squares of x_t on x_{t-1..t-p},
 *    no intercept (the series is already detrended); var_w = RSS / (n - p).
 *  - Maximum likelihood of AR(p) plus white measurement noise: maximises the exact
 *    Kalman-filter innovation likelihood (stationary initial state) over a, var_w,
 *    var_v, with the AR part kept stationary by a partial-autocorrelation
 *    parametrisation (Jones 1980). Standard errors from the inverse observed
 *    information (numerical Hessian).
 *  Every estimator except ML reports var_v = 0.
 *
 * Thread-safety: a gyrf_ar handle is used by one thread at a time; distinct
 * handles are independent. The stateless functions are thread-safe.
 */
#ifndef GYRF_AR_H
#define GYRF_AR_H

#include <gyrf/gyrf-common.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Largest AR order libgyrf accepts. */
#define GYRF_AR_MAX_ORDER 64

/* An AR identifier: its settings and, after gyrf_ar_identify(), its result. */
typedef struct gyrf_ar gyrf_ar;

/* AR estimators. Pinned values. */
typedef enum gyrf_ar_method {
    GYRF_AR_YULE_WALKER = 0,
    GYRF_AR_BURG = 1,
    GYRF_AR_LEAST_SQUARES = 2,
    GYRF_AR_MAX_LIKELIHOOD = 3
} gyrf_ar_method;

/* Detrending applied before the fit. Pinned values. */
typedef enum gyrf_detrend {
    GYRF_DETREND_NONE = 0,
    GYRF_DETREND_MEAN = 1,
    GYRF_DETREND_LINEAR = 2
} gyrf_detrend;

/* What to do with detected outliers. Pinned values.
 * OFF: no detection. FLAG: detect and report, data unchanged. REPLACE: detect,
 * report, and replace each by its window median. REJECT: detect and fail with
 * GYRF_E_BAD_DATA if there is any (the message names the first index). */
typedef enum gyrf_outlier_mode {
    GYRF_OUTLIERS_OFF = 0,
    GYRF_OUTLIERS_FLAG = 1,
    GYRF_OUTLIERS_REPLACE = 2,
    GYRF_OUTLIERS_REJECT = 3
} gyrf_outlier_mode;

/* Order-selection criterion (formulas above). Pinned values. */
typedef enum gyrf_criterion {
    GYRF_CRITERION_AIC = 0,
    GYRF_CRITERION_BIC = 1
} gyrf_criterion;

/* Settings of a gyrf_ar, set with gyrf_ar_set_param(). Enumerated settings take
 * the enum value as a double. Pinned values; new keys are appended. */
typedef enum gyrf_ar_param {
    GYRF_AR_PARAM_METHOD = 0,            /* gyrf_ar_method; default YULE_WALKER */
    GYRF_AR_PARAM_ORDER = 1,             /* fixed order 1..64, or 0 = select by criterion
                                            over 1..MAX_ORDER; default 0 */
    GYRF_AR_PARAM_MAX_ORDER = 2,         /* 1..64; default 10 */
    GYRF_AR_PARAM_CRITERION = 3,         /* gyrf_criterion; default BIC */
    GYRF_AR_PARAM_DETREND = 4,           /* gyrf_detrend; default MEAN */
    GYRF_AR_PARAM_OUTLIERS = 5,          /* gyrf_outlier_mode; default FLAG */
    GYRF_AR_PARAM_OUTLIER_THRESHOLD = 6, /* t in robust standard deviations, 1..1e6;
                                            default 5 */
    GYRF_AR_PARAM_OUTLIER_WINDOW = 7,    /* half-width h in samples, 0..1e7; 0 = whole
                                            series; default 50 */
    GYRF_AR_PARAM_LJUNG_BOX_LAGS = 8     /* h, 0..1e6; 0 = automatic: max(min(10, n/5),
                                            p + 1); default 0 */
} gyrf_ar_param;

/* Scalar results, read with gyrf_ar_get(). Pinned values. */
typedef enum gyrf_ar_value {
    GYRF_AR_N = 0,                 /* samples used */
    GYRF_AR_RATE_HZ = 1,           /* sample rate given to identify, Hz */
    GYRF_AR_MEAN = 2,              /* mean removed (input unit); for LINEAR the line's
                                      value at the series midpoint; 0 for NONE */
    GYRF_AR_TREND_SLOPE = 3,       /* slope removed, input unit per second (LINEAR), else 0 */
    GYRF_AR_ORDER = 4,             /* p of the selected model */
    GYRF_AR_NOISE_VAR = 5,         /* var_w, input unit squared */
    GYRF_AR_NOISE_VAR_SE = 6,      /* its standard error (asymptotic) */
    GYRF_AR_MEASUREMENT_VAR = 7,   /* var_v, input unit squared (0 unless ML) */
    GYRF_AR_MEASUREMENT_VAR_SE = 8,/* its standard error (0 unless ML) */
    GYRF_AR_LOGLIK = 9,            /* lnL of the selected model (see above) */
    GYRF_AR_AIC = 10,
    GYRF_AR_BIC = 11,
    GYRF_AR_LJUNG_BOX_LAGS = 12,   /* h */
    GYRF_AR_LJUNG_BOX_Q = 13,
    GYRF_AR_LJUNG_BOX_P = 14,      /* NaN when h <= p */
    GYRF_AR_ADF_STAT = 15,         /* ADF tau statistic (constant, no trend) */
    GYRF_AR_ADF_P = 16,            /* MacKinnon (1994) p-value */
    GYRF_AR_ADF_LAGS = 17,         /* lagged differences used */
    GYRF_AR_JB_STAT = 18,          /* Jarque-Bera of the pre-treated series */
    GYRF_AR_JB_P = 19,
    GYRF_AR_RESID_JB_STAT = 20,    /* Jarque-Bera of the residuals */
    GYRF_AR_RESID_JB_P = 21,
    GYRF_AR_OUTLIER_COUNT = 22,
    GYRF_AR_STATIONARY = 23,       /* 1 if every characteristic root has modulus < 1, else 0 */
    GYRF_AR_MAX_ROOT_MODULUS = 24,
    GYRF_AR_METHOD = 25,           /* gyrf_ar_method used */
    GYRF_AR_CRITERION_VALUE = 26   /* value of the configured criterion for the model */
} gyrf_ar_value;

/* Array results, read with gyrf_ar_get_array(). Pinned values. */
typedef enum gyrf_ar_array {
    GYRF_AR_COEF = 0,              /* a_1..a_p (p values), sign convention above */
    GYRF_AR_COEF_SE = 1,           /* their standard errors (p values) */
    GYRF_AR_ROOTS_MODULUS = 2,     /* moduli of the p characteristic roots, descending */
    GYRF_AR_ROOTS_REAL = 3,        /* the roots, real parts (same order) */
    GYRF_AR_ROOTS_IMAG = 4,        /* the roots, imaginary parts (same order) */
    GYRF_AR_CRITERION_BY_ORDER = 5,/* criterion value for orders 1..max_order (NaN where not
                                      fitted); a single value for a fixed order */
    GYRF_AR_RESIDUALS = 6,         /* residuals (LS/YW/Burg: x_t - sum a_i x_{t-i},
                                      t = p..n-1; ML: standardised innovations, n values) */
    GYRF_AR_PRETREATED = 7         /* the pre-treated series the model was fitted to (n) */
} gyrf_ar_array;

/* Create an identifier with default settings in *out (caller owns it; free with
 * gyrf_ar_destroy). Errors: GYRF_E_INVALID_ARG (out NULL), GYRF_E_NO_MEMORY; *out
 * is NULL on error when out is not NULL. Thread-safe. Since 0.1. */
GYRF_API gyrf_status gyrf_ar_create(gyrf_ar **out) GYRF_NOEXCEPT;

/* Free an identifier and its result. NULL is a no-op. Since 0.1. */
GYRF_API void gyrf_ar_destroy(gyrf_ar *ar) GYRF_NOEXCEPT;

/* Change one setting (keys and ranges at gyrf_ar_param). Takes effect at the next
 * gyrf_ar_identify(); an existing result is kept. Errors: GYRF_E_INVALID_ARG (ar
 * NULL, unknown key, value not finite, out of range, or not an integer where one
 * is needed); the setting is then unchanged. Since 0.1. */
GYRF_API gyrf_status gyrf_ar_set_param(gyrf_ar *ar, gyrf_ar_param key, double value) GYRF_NOEXCEPT;

/* Read one setting into *value. Errors: GYRF_E_INVALID_ARG (NULL, unknown key).
 * Since 0.1. */
GYRF_API gyrf_status gyrf_ar_get_param(const gyrf_ar *ar, gyrf_ar_param key, double *value) GYRF_NOEXCEPT;

/* Valid range [*lo, *hi] of a setting (enumerations: first and last value).
 * Errors: GYRF_E_INVALID_ARG (unknown key, NULL output). Thread-safe. Since 0.1. */
GYRF_API gyrf_status gyrf_ar_param_bounds(gyrf_ar_param key, double *lo, double *hi) GYRF_NOEXCEPT;

/* Identify the drift model of n samples x[0..n-1] (one gyro axis, any rate unit,
 * uniformly sampled at rate_hz > 0 Hz). The array is read, not kept or modified.
 * On success the previous result is replaced; on error it is kept unchanged and
 * gyrf_ar_last_error() tells why.
 * Errors: GYRF_E_INVALID_ARG (ar or x NULL, rate_hz not finite or <= 0, fixed
 * order outside 1..64), GYRF_E_BAD_DATA (a non-finite sample: the message names
 * its index; a constant series; outliers with mode REJECT),
 * GYRF_E_NOT_ENOUGH_DATA (n < 3 (p + 1) or n < 10 for the order(s) asked),
 * GYRF_E_NUMERICAL (the estimator failed, e.g. ML did not converge),
 * GYRF_E_NO_MEMORY. Cost: O(n (p + log)) plus, for ML, a few hundred Kalman
 * passes per candidate order. Since 0.1. */
GYRF_API gyrf_status gyrf_ar_identify(gyrf_ar *ar, const double *x, size_t n, double rate_hz) GYRF_NOEXCEPT;

/* Read one scalar result into *value. Errors: GYRF_E_INVALID_ARG (NULL, unknown
 * key), GYRF_E_STATE (no successful identify yet). Since 0.1. */
GYRF_API gyrf_status gyrf_ar_get(const gyrf_ar *ar, gyrf_ar_value key, double *value) GYRF_NOEXCEPT;

/* Copy one array result into out[0..capacity-1] and store its length in *count.
 * If out is NULL or capacity < *count, nothing is copied and GYRF_OK is returned
 * with *count set (two-call idiom). Errors: GYRF_E_INVALID_ARG (ar or count NULL,
 * unknown key), GYRF_E_STATE (no result yet). Since 0.1. */
GYRF_API gyrf_status gyrf_ar_get_array(const gyrf_ar *ar, gyrf_ar_array key,
                                       double *out, size_t capacity, size_t *count) GYRF_NOEXCEPT;

/* Indices (0-based, ascending) of the detected outliers, two-call idiom as
 * gyrf_ar_get_array(). Errors: as gyrf_ar_get_array(). Since 0.1. */
GYRF_API gyrf_status gyrf_ar_outlier_indices(const gyrf_ar *ar, size_t *out,
                                             size_t capacity, size_t *count) GYRF_NOEXCEPT;

/* Message describing the last error of this handle, with detail (which argument,
 * which value, which index), or "" after a success. Never NULL (also for ar NULL:
 * then a static text). Valid until the next call on the handle. Since 0.1. */
GYRF_API const char *gyrf_ar_last_error(const gyrf_ar *ar) GYRF_NOEXCEPT;

/* Companion-form state space of an AR(p) model, 1 <= p <= 64:
 *   x_k = A x_{k-1} + G w_k,  y_k = C x_k + v_k,  x_k = [z_k, z_{k-1}, ..., z_{k-p+1}]
 * A (p*p, row-major) has first row a_1..a_p and the shifted identity below;
 * Q = G var_w G^T (p*p, row-major) is var_w at [0][0] and 0 elsewhere;
 * C (p) is [1, 0, ..., 0]. Any of A, Q, C may be NULL. Errors: GYRF_E_INVALID_ARG
 * (coef NULL, p outside 1..64, var_w not finite or < 0). Thread-safe. Since 0.1. */
GYRF_API gyrf_status gyrf_ar_state_space(const double *coef, size_t p, double var_w,
                                         double *A, double *Q, double *C) GYRF_NOEXCEPT;

/* Exact (linear) Kalman filter of the model above over y[0..n-1], started from
 * the stationary distribution of the state (mean 0, covariance the Toeplitz
 * matrix of the AR autocovariances). Writes the filtered drift E[z_k | y_0..y_k]
 * into z[k] and its posterior standard deviation into z_sd[k], and the exact
 * Gaussian log-likelihood sum_k -1/2 (ln(2 pi f_k) + e_k^2 / f_k) of the
 * innovations e_k (variances f_k) into *loglik. Any of z, z_sd, loglik may be NULL.
 * Units: those of y (var_w, var_v in that unit squared).
 * Errors: GYRF_E_INVALID_ARG (coef or y NULL, p outside 1..64, n = 0, a variance
 * not finite or negative, var_w = var_v = 0, model not stationary: the message
 * is not available for stateless calls, the status says it), GYRF_E_BAD_DATA (a
 * non-finite y), GYRF_E_NO_MEMORY. Thread-safe. Since 0.1. */
GYRF_API gyrf_status gyrf_ar_kalman_filter(const double *coef, size_t p, double var_w,
                                           double var_v, const double *y, size_t n,
                                           double *z, double *z_sd, double *loglik) GYRF_NOEXCEPT;

/* The names of each enumerated setting, as the gyrf tool's options and
 * Python's keywords take them: methods "yw", "burg", "ls", "ml"; criteria
 * "aic", "bic"; detrending "none", "mean", "linear"; outlier modes "off",
 * "flag", "replace", "reject". *_name returns NULL for an unknown value (a
 * family is its values 0, 1, ... up to the first without a name); *_from_name
 * returns GYRF_E_INVALID_ARG for an unknown name or NULL, leaving *out as it
 * was; *_description is one line for help text (NULL for an unknown value).
 * Static strings. Thread-safe. Since 0.9. */
GYRF_API const char *gyrf_ar_method_name(gyrf_ar_method method) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_ar_method_from_name(const char *name, gyrf_ar_method *out) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_ar_method_description(gyrf_ar_method method) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_criterion_name(gyrf_criterion criterion) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_criterion_from_name(const char *name, gyrf_criterion *out) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_detrend_name(gyrf_detrend detrend) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_detrend_from_name(const char *name, gyrf_detrend *out) GYRF_NOEXCEPT;
GYRF_API const char *gyrf_outlier_mode_name(gyrf_outlier_mode mode) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_outlier_mode_from_name(const char *name, gyrf_outlier_mode *out) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_AR_H */
