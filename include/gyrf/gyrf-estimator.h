/* gyrf-estimator.h: streaming drift estimation with the exact Kalman filter
 * (KF), the unscented Kalman filter (UKF), the sequential-importance-resampling
 * particle filter (PF), the regularized particle filter (RPF, the method
 * paper's) and the particle filter with the locally optimal proposal (OPF).
 *
 * Model per axis (see gyrf-ar.h): z_k = a_1 z_{k-1} + ... + a_p z_{k-p} + w_k,
 * y_k = z_k + v_k, state x_k = [z_k .. z_{k-p+1}], started from its stationary
 * distribution. One handle filters 1..16 axes, each with its own model (all of
 * the same order p; pad shorter models with zero coefficients).
 *
 * The per-sample path (gyrf_push_sample, gyrf_push_block, gyrf_estimate)
 * allocates nothing, takes no lock and does no I/O: every buffer is sized at
 * creation or when a setting that changes sizes is applied.
 *
 * Randomness: one xoshiro256++ generator per handle, seeded by
 * GYRF_PARAM_SEED; the same seed, settings and samples give bit-identical
 * output. No global state: handles used from different threads are
 * independent. One handle is used by one thread at a time.
 */
#ifndef GYRF_ESTIMATOR_H
#define GYRF_ESTIMATOR_H

#include <gyrf/gyrf-common.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A drift estimator for one or more gyro axes (named gyrf_estimator, not
 * gyrf, so that C++ code can keep a namespace gyrf). */
typedef struct gyrf_estimator gyrf_estimator;

/* Estimation methods. Pinned values. */
typedef enum gyrf_method {
    GYRF_METHOD_KF = 0,  /* exact linear Kalman filter: optimal for this model */
    GYRF_METHOD_UKF = 1, /* unscented Kalman filter (scaled sigma points) */
    GYRF_METHOD_PF = 2,  /* SIR particle filter, prior proposal (the paper's "PF") */
    GYRF_METHOD_RPF = 3, /* regularized PF: Epanechnikov jitter after resampling (the paper's method) */
    GYRF_METHOD_OPF = 4  /* PF with the locally optimal proposal (closed form for this model) */
} gyrf_method;

/* Resampling schemes. Pinned values. */
typedef enum gyrf_resampler {
    GYRF_RESAMPLE_SYSTEMATIC = 0,  /* default */
    GYRF_RESAMPLE_STRATIFIED = 1,
    GYRF_RESAMPLE_MULTINOMIAL = 2,
    GYRF_RESAMPLE_RESIDUAL = 3
} gyrf_resampler;

/* Settings, with gyrf_set_param(). Pinned values. Changing PARTICLES,
 * SEED, RESAMPLER or an UKF parameter resets the filter (gyrf_reset). */
typedef enum gyrf_param {
    GYRF_PARAM_PARTICLES = 0,     /* particles per axis, 1..1e15 (bounded in practice by memory: GYRF_E_NO_MEMORY); default 200 */
    GYRF_PARAM_SEED = 1,          /* RNG seed, integer 0..2^53; default 1 */
    GYRF_PARAM_RESAMPLER = 2,     /* gyrf_resampler; default SYSTEMATIC */
    GYRF_PARAM_ESS_THRESHOLD = 3, /* resample when ESS < threshold N, 0..1; default 0.5 (1 = every step) */
    GYRF_PARAM_UKF_ALPHA = 4,     /* sigma-point spread, (0, 1]; default 1e-3 */
    GYRF_PARAM_UKF_BETA = 5,      /* prior knowledge, >= 0; default 2 (Gaussian) */
    GYRF_PARAM_UKF_KAPPA = 6,     /* secondary scaling, >= 0; default 0 */
    GYRF_PARAM_COLLAPSE_GUARD = 7 /* 1 (default): PF and RPF draw from the locally optimal proposal
                                     while var_v < var_w (the likelihood sharper than the prior's
                                     one-step predictive), which keeps the particle cloud from
                                     collapsing; 0: the textbook SIR filter (the method paper's
                                     PF). Since 0.3 */
} gyrf_param;

/* Estimate of one axis after the last sample. Size-versioned: set
 * struct_size = sizeof(gyrf_state) before calling; fields added in later
 * releases go at the end, and an older caller's smaller struct is filled only
 * up to its size. */
typedef struct gyrf_state {
    size_t struct_size;
    double drift;          /* filtered drift z_k (unit of y) */
    double drift_std;      /* its posterior standard deviation (particle methods: the weighted cloud's
                              spread, the RPF's kernel included, never below the floor of collapsed_steps) */
    double compensated;    /* y_k - drift: the drift-compensated gyro output */
    double ess;            /* effective sample size before resampling (particle methods), else 0 */
    uint64_t resamples;    /* resampling steps so far (particle methods) */
    uint64_t samples;      /* samples pushed (prediction-only gap steps not counted) */
    uint64_t gap_steps;    /* sample periods missing in the time stamps (bridged by prediction-only
                              steps or a restart from the prior, see gyrf_push_sample) */
    /* Since 0.3 (struct_size tells whether the library filled them): */
    uint64_t collapsed_steps;        /* particle methods: steps whose weighted cloud was under half the width
                                        no posterior of the model goes below, sqrt(var_w var_v / (var_w + var_v))
                                        (drift_std is never reported below that floor, so never 0) */
    uint64_t guarded_steps;          /* PF/RPF: steps drawn from the locally optimal proposal by the
                                        collapse guard (GYRF_PARAM_COLLAPSE_GUARD) */
    /* Since 0.4: */
    uint64_t predicted_steps;        /* prediction-only steps run for gaps on this axis */
    uint64_t prior_resets;           /* gaps past this axis's prior horizon, bridged by one restart
                                        from the stationary prior instead of steps */
} gyrf_state;

/* Create an estimator for `axes` axes (1..16) with method `method`, all of AR
 * order p (1..64): coef holds axes * p coefficients, row-major (axis 0's a_1..a_p
 * first, sign convention of gyrf-ar.h), var_w and var_v one value per axis (> 0
 * and >= 0 respectively, unit of y squared), rate_hz the sample rate (> 0).
 * Arrays are copied. Non-stationary models are refused unless force_nonstationary
 * is 1 (the prior is then a wide diagonal covariance, 1e6 var_w).
 * Errors: GYRF_E_INVALID_ARG (any argument out of range: the status only, *out
 * NULL), GYRF_E_NO_MEMORY. Since 0.1. */
GYRF_API gyrf_status gyrf_create(gyrf_estimator **out, gyrf_method method, size_t axes, const double *coef, size_t p,
                                 const double *var_w, const double *var_v, double rate_hz, int force_nonstationary) GYRF_NOEXCEPT;

/* Create an estimator whose drift is a general linear-Gaussian state model,
 * per axis:  x_k = F x_{k-1} + w_k, w_k ~ N(0, Q);  y_k = x_k[0] + v_k,
 * v_k ~ N(0, var_v);  x_0 ~ N(0, P0). The drift is the first state component
 * (any model whose drift is a linear function of its state can be put in such
 * a basis; gyrf_model_from_noise does). `axes` 1..16 axes of state dimension n
 * (1..64): F, Q and P0 hold axes * n * n values, row-major, axis 0 first;
 * var_v one value per axis, unit of y squared; rate_hz > 0. Arrays are copied.
 * Q and P0 must be symmetric and positive semi-definite (to 1e-9 relative),
 * Q[0][0] + var_v > 0; particle methods need var_v > 0. F need not be stable:
 * a model with an eigenvalue of modulus >= 1 (a random walk) has no prior
 * horizon, so a time-stamp gap of more than 2^20 periods is refused (see
 * gyrf_push_sample). Everything else (settings, pushing, estimates) is as for
 * gyrf_create; gyrf_shape reports n as the order.
 * Errors: GYRF_E_INVALID_ARG (any argument out of range: the status only, *out
 * NULL), GYRF_E_NO_MEMORY. Since 0.6. */
GYRF_API gyrf_status gyrf_create_state_space(gyrf_estimator **out, gyrf_method method, size_t axes, size_t n,
                                             const double *F, const double *Q, const double *P0,
                                             const double *var_v, double rate_hz) GYRF_NOEXCEPT;

/* The drift model of one axis from its IEEE Std 952 noise terms (see
 * gyrf_model_from_noise). State x = [drift, Gauss-Markov part]; the drift is a
 * random walk (from K) plus a first-order Gauss-Markov process standing in for
 * flicker noise (from B), measured in white noise (from N and Q). Size-versioned
 * as gyrf_state: set struct_size = sizeof(gyrf_noise_model) first. */
typedef struct gyrf_noise_model {
    size_t struct_size;
    double F[4];      /* 2 x 2, row-major: [[1, phi - 1], [0, phi]] */
    double Q[4];      /* process noise covariance: [[rw + gm, gm], [gm, gm]] */
    double P0[4];     /* prior covariance: [[bias_sd^2 + s^2, s^2], [s^2, s^2]] */
    double var_v;     /* white measurement noise per sample, N^2 rate + 2 Q^2 rate^2 [U^2] */
    double rw_var;    /* random-walk increment per sample, K^2 / rate [U^2] */
    double gm_sigma;  /* stationary standard deviation s of the Gauss-Markov part [U] */
    double gm_tau_s;  /* its correlation time T [s] */
    double gm_phi;    /* exp(-1 / (rate T)) */
    double gm_var;    /* its increment variance per sample, s^2 (1 - phi^2) [U^2] */
} gyrf_noise_model;

/* From Allan terms to a filter model. terms[5]: Q, N, B, K, R in the base units
 * of gyrf_allan_noise for a rate input in U/s (Q [U], N [U/sqrt(s)], B [U/s],
 * K [U/s/sqrt(s)]; R is not modelled: remove a ramp before filtering), each
 * finite and >= 0 (pass 0, or an upper bound, for a term the record does not
 * resolve). floor_tau_s: the tau of the Allan floor (GYRF_FIT_BIAS_INSTABILITY_TAU);
 * the Gauss-Markov part has T = floor_tau_s / 1.8926 and s = 0.664 B / 0.6174,
 * so that its Allan deviation peaks where and as high as the floor (IEEE 952
 * Annex C: the ADEV of a Gauss-Markov process peaks at 1.8926 T at 0.6174 s;
 * flicker noise's floor is 0.664 B). NaN or <= 0: no floor, no Gauss-Markov
 * part (its rows are then zero). bias_sd: prior standard deviation of the bias
 * at the first sample [U/s], >= 0; NaN for the default sqrt(var_v + s^2)
 * (after removing the record's mean, the bias is known to about one sample's
 * noise). rate_hz > 0. Pass out->F, Q, P0, var_v to gyrf_create_state_space
 * with n = 2. Errors: GYRF_E_INVALID_ARG (terms NULL, a term negative or not
 * finite, all of Q, N, B, K zero, rate_hz out of range, out NULL or its
 * struct_size smaller than its first member). Thread-safe. Since 0.6. */
GYRF_API gyrf_status gyrf_model_from_noise(const double *terms, double floor_tau_s, double bias_sd, double rate_hz,
                                           gyrf_noise_model *out) GYRF_NOEXCEPT;

/* Free an estimator. NULL is a no-op. Since 0.1. */
GYRF_API void gyrf_destroy(gyrf_estimator *g) GYRF_NOEXCEPT;

/* Change a setting (see gyrf_param). May allocate (PARTICLES); not for the
 * per-sample path. Errors: GYRF_E_INVALID_ARG (unknown key, value out of range,
 * a particle setting on a KF/UKF handle is accepted and ignored),
 * GYRF_E_NO_MEMORY (the previous size is kept). Since 0.1. */
GYRF_API gyrf_status gyrf_set_param(gyrf_estimator *g, gyrf_param key, double value) GYRF_NOEXCEPT;

/* The handle's shape: method, number of axes and AR order p (any output may be
 * NULL). Lets a caller (or a language binding) size the arrays it passes to
 * gyrf_push_sample and gyrf_push_block. Errors: GYRF_E_INVALID_ARG (g NULL or
 * not an estimator). Thread-safety as for gyrf_estimate. Since 0.2. */
GYRF_API gyrf_status gyrf_shape(const gyrf_estimator *g, gyrf_method *method, size_t *axes, size_t *order) GYRF_NOEXCEPT;

/* Back to the stationary prior, sample count 0, RNG reseeded. Keeps
 * allocations. Since 0.1. */
GYRF_API gyrf_status gyrf_reset(gyrf_estimator *g) GYRF_NOEXCEPT;

/* One sample of every axis, y[0..axes-1], taken at t_s seconds. Time stamps
 * must increase: a step of k sample periods (rounded; k >= 2) is a gap of
 * k - 1 missing samples. Each axis bridges it with k - 1 prediction-only steps,
 * or, when k - 1 reaches the axis's prior horizon H (the least power of two
 * with ||F^H|| below 1e-9, F the companion matrix; such a prediction equals the
 * stationary prior to that precision), with one restart from the stationary
 * prior (counted in prior_resets). H is at most 2^20, so a gap costs at most
 * 2^20 prediction steps per axis whatever its length. A model without a horizon
 * (non-stationary, or memory longer than 2^20 steps) refuses a gap of more
 * than 2^20 periods. Errors (GYRF_E_BAD_DATA, state unchanged): a time stamp
 * less than half a period after the previous one, a step of more than 2^62
 * periods, a gap too long for the model, a non-finite t_s or y. The first
 * sample's time stamp is free. RT-safe. Since 0.1 (horizon since 0.4). */
GYRF_API gyrf_status gyrf_push_sample(gyrf_estimator *g, double t_s, const double *y) GYRF_NOEXCEPT;

/* n uniformly spaced samples, y row-major n x axes; the first at the next
 * sample period (or at t = 0 for a fresh handle). drift_out (n x axes, may be
 * NULL) receives the filtered drift after each sample. All samples are checked
 * first: a non-finite value rejects the block (GYRF_E_BAD_DATA, message names
 * the index) and changes nothing. RT-safe. Since 0.1. */
GYRF_API gyrf_status gyrf_push_block(gyrf_estimator *g, const double *y, size_t n, double *drift_out) GYRF_NOEXCEPT;

/* The estimate of axis `axis` (see gyrf_state). Errors: GYRF_E_INVALID_ARG (NULL,
 * axis out of range, struct_size < the size of its first member), GYRF_E_STATE
 * (no sample yet). RT-safe. Since 0.1. */
GYRF_API gyrf_status gyrf_estimate(const gyrf_estimator *g, size_t axis, gyrf_state *out) GYRF_NOEXCEPT;

/* Last error message of the handle, never NULL. Since 0.1. */
GYRF_API const char *gyrf_last_error(const gyrf_estimator *g) GYRF_NOEXCEPT;

/* Name of a method ("kf", "ukf", "pf", "rpf", "opf"), or NULL for an unknown
 * value; and the reverse (returns GYRF_E_INVALID_ARG for an unknown name or
 * NULL). The methods are the values 0, 1, 2, ... up to the first that has no
 * name: enumerate them that way rather than keeping a list. Thread-safe.
 * Since 0.1. */
GYRF_API const char *gyrf_method_name(gyrf_method method) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_method_from_name(const char *name, gyrf_method *method) GYRF_NOEXCEPT;

/* One line describing a method (static storage, for help text), or NULL for
 * an unknown value. Thread-safe. Since 0.4. */
GYRF_API const char *gyrf_method_description(gyrf_method method) GYRF_NOEXCEPT;

/* 1 for a particle method (PF, RPF, OPF: a random estimate with a particle
 * count, seed and resampler, needing var_v > 0), 0 for the others, -1 for an
 * unknown value. Thread-safe. Since 0.4. */
GYRF_API int gyrf_method_is_particle(gyrf_method method) GYRF_NOEXCEPT;

/* Name of a resampling scheme ("systematic", "stratified", "multinomial",
 * "residual"), or NULL for an unknown value (enumerate from 0 as for the
 * methods); the reverse returns GYRF_E_INVALID_ARG for an unknown name or
 * NULL. Thread-safe. Since 0.4. */
GYRF_API const char *gyrf_resampler_name(gyrf_resampler resampler) GYRF_NOEXCEPT;
GYRF_API gyrf_status gyrf_resampler_from_name(const char *name, gyrf_resampler *resampler) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_ESTIMATOR_H */
