/* gyrf.i: the one SWIG interface of libgyrf, over the public C headers.
 *
 * Handles become classes: each method is declared in %extend without a body,
 * so SWIG calls the C function <struct>_<method> itself (gyrf_allan.compute ->
 * gyrf_allan_compute). Only constructors and destructors have bodies: they
 * adapt the create/destroy idiom (out-parameter + status) to a constructor
 * that raises. Every non-OK gyrf_status becomes the target language's error,
 * carrying gyrf_strerror() text and the handle's detail message.
 *
 * Languages: Python (numpy arrays in and out, package gyrf, module gyrf.capi)
 * and Octave (module gyrf, column vectors and matrices). The array typemaps
 * are the only per-language part; they are grouped in GYRF_* macros below.
 */

#ifdef SWIGPYTHON
%module(package="gyrf", threads="1", docstring="libgyrf C API, wrapped by SWIG (use the gyrf package)") capi
#else
%module gyrf
#endif

%{
#include <gyrf/gyrf.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Error raised by a constructor adapter, read by %exception below (per
 * thread: constructors may run in parallel with the GIL released). */
#ifdef __cplusplus
static thread_local gyrf_status gyrf_swig_pending = GYRF_OK;
static thread_local char gyrf_swig_pending_detail[512];
#else
static _Thread_local gyrf_status gyrf_swig_pending = GYRF_OK;
static _Thread_local char gyrf_swig_pending_detail[512];
#endif

static void gyrf_swig_set_pending(gyrf_status st, const char *detail)
{
    gyrf_swig_pending = st;
    snprintf(gyrf_swig_pending_detail, sizeof gyrf_swig_pending_detail, "%s", detail ? detail : "");
}

/* "strerror text: detail" (or the text alone when the detail is empty). */
static const char *gyrf_swig_message(char *buf, size_t size, gyrf_status st, const char *detail)
{
    if (detail && detail[0])
        snprintf(buf, size, "%s: %s", gyrf_strerror(st), detail);
    else
        snprintf(buf, size, "%s", gyrf_strerror(st));
    return buf;
}

/* Constructor and destructor adapters (SWIG calls new_<struct> and
 * delete_<struct> for body-less %extend constructors and destructors). */
static gyrf_ar *new_gyrf_ar(void)
{
    gyrf_ar *h = NULL;
    gyrf_status st = gyrf_ar_create(&h);
    if (st != GYRF_OK)
        gyrf_swig_set_pending(st, "gyrf_ar_create");
    return h;
}
static void delete_gyrf_ar(gyrf_ar *h) { gyrf_ar_destroy(h); }

static gyrf_allan *new_gyrf_allan(void)
{
    gyrf_allan *h = NULL;
    gyrf_status st = gyrf_allan_create(&h);
    if (st != GYRF_OK)
        gyrf_swig_set_pending(st, "gyrf_allan_create");
    return h;
}
static void delete_gyrf_allan(gyrf_allan *h) { gyrf_allan_destroy(h); }

static gyrf_allan_stream *new_gyrf_allan_stream(double rate_hz, unsigned max_octave)
{
    gyrf_allan_stream *h = NULL;
    gyrf_status st = gyrf_allan_stream_create(&h, rate_hz, max_octave);
    if (st != GYRF_OK)
        gyrf_swig_set_pending(st, "gyrf_allan_stream_create: rate_hz must be > 0, max_octave 1..40");
    return h;
}
static void delete_gyrf_allan_stream(gyrf_allan_stream *h) { gyrf_allan_stream_destroy(h); }

/* coef: axes x p row-major; var_w and var_v: one per axis. */
static gyrf_estimator *new_gyrf_estimator(gyrf_method method, const double *coef, size_t axes, size_t p,
                                          const double *var_w, size_t n_var_w, const double *var_v,
                                          size_t n_var_v, double rate_hz, int force_nonstationary)
{
    gyrf_estimator *h = NULL;
    if (n_var_w != axes || n_var_v != axes) {
        char detail[160];
        snprintf(detail, sizeof detail, "var_w and var_v need one value per axis (%zu axes; got %zu and %zu)",
                 axes, n_var_w, n_var_v);
        gyrf_swig_set_pending(GYRF_E_INVALID_ARG, detail);
        return NULL;
    }
    /* Name the one argument at fault (gyrf_create has no handle to carry a
     * message); what is left for the generic text is stationarity. */
    char detail[200];
    const int particles = gyrf_method_is_particle(method) == 1;
    if (axes < 1 || axes > 16)
        snprintf(detail, sizeof detail, "coef: 1..16 axes (rows), got %zu", axes);
    else if (p < 1 || p > 64)
        snprintf(detail, sizeof detail, "coef: AR order 1..64 (columns), got %zu", p);
    else if (!(rate_hz > 0.0) || !isfinite(rate_hz))
        snprintf(detail, sizeof detail, "rate: must be finite and > 0 Hz, got %g", rate_hz);
    else
        detail[0] = '\0';
    for (size_t a = 0; a < axes && !detail[0] && axes <= 16; ++a) {
        if (!(var_w[a] > 0.0) || !isfinite(var_w[a]))
            snprintf(detail, sizeof detail, "noise_var[%zu] = %g: must be finite and > 0", a, var_w[a]);
        else if (!(var_v[a] >= 0.0) || !isfinite(var_v[a]))
            snprintf(detail, sizeof detail, "measurement_var[%zu] = %g: must be finite and >= 0", a, var_v[a]);
        else if (particles && !(var_v[a] > 0.0))
            snprintf(detail, sizeof detail,
                     "measurement_var[%zu] = 0: the particle filters need measurement_var > 0 (identify with "
                     "method=\"ml\", or use method \"kf\"/\"ukf\")", a);
    }
    if (detail[0]) {
        gyrf_swig_set_pending(GYRF_E_INVALID_ARG, detail);
        return NULL;
    }
    gyrf_status st = gyrf_create(&h, method, axes, coef, p, var_w, var_v, rate_hz, force_nonstationary);
    if (st != GYRF_OK)
        gyrf_swig_set_pending(st, st == GYRF_E_INVALID_ARG || st == GYRF_E_NUMERICAL
                                      ? "coef: not a finite, stationary AR model (a characteristic root on or "
                                        "outside the unit circle); pass force_nonstationary to filter it anyway"
                                      : "gyrf_create failed");
    return h;
}
static void delete_gyrf_estimator(gyrf_estimator *h) { gyrf_destroy(h); }

/* Method names SWIG derives for the estimator (its C functions are gyrf_*,
 * not gyrf_estimator_*): aliases, not wrappers. */
#define gyrf_estimator_set_param gyrf_set_param
#define gyrf_estimator_reset gyrf_reset
#define gyrf_estimator_push_sample gyrf_push_sample
#define gyrf_estimator_push_block gyrf_push_block
#define gyrf_estimator_estimate gyrf_estimate
#define gyrf_estimator_last_error gyrf_last_error
#define gyrf_estimator_shape gyrf_shape

/* The estimator's axis count, for sizing per-sample arrays (0 on a bad handle). */
static size_t gyrf_swig_axes(const gyrf_estimator *g)
{
    size_t axes = 0;
    if (gyrf_shape(g, NULL, &axes, NULL) != GYRF_OK)
        return 0;
    return axes;
}
%}

%include "stdint.i"
%include "exception.i"
%include "typemaps.i"

/* ---- Language-specific pieces ------------------------------------------ */

#ifdef SWIGPYTHON
%include "python-arrays.i"
/* The GIL is held by default and released (%thread) around the calls that
 * can run long: identification, Allan analysis, block filtering. */
%nothread;
#endif
#ifdef SWIGOCTAVE
%include "octave-arrays.i"
#endif

/* Constructors report through the pending error; every call is wrapped so a
 * constructor's failure raises (GIL released around $action for %thread
 * functions; the check runs after it is taken back). */
%exception {
    gyrf_swig_pending = GYRF_OK;
    $action
    if (gyrf_swig_pending != GYRF_OK) {
        char gyrf_swig_buf[640];
        GYRF_RAISE(gyrf_swig_pending, gyrf_swig_message(gyrf_swig_buf, sizeof gyrf_swig_buf, gyrf_swig_pending,
                                                         gyrf_swig_pending_detail));
    }
}

/* A status return becomes "no value" or an error with the handle's detail. */
%define GYRF_STATUS_OF(DETAIL)
/* (typemaps declared in a class scope hide the global ones: the class's
 * output arguments are applied here too) */
%apply double *OUTPUT { double *value, double *sigma };
%apply size_t *OUTPUT { size_t *axes, size_t *order };
%typemap(out) gyrf_status {
    if ($1 != GYRF_OK) {
        char gyrf_swig_buf[640];
        GYRF_RAISE($1, gyrf_swig_message(gyrf_swig_buf, sizeof gyrf_swig_buf, $1, DETAIL));
    }
    GYRF_VOID_RESULT;
}
%enddef

/* ---- Enums, constants, version, free functions -------------------------- */

%ignore gyrf_ar_create;
%ignore gyrf_ar_destroy;
%ignore gyrf_ar_set_param;
%ignore gyrf_ar_get_param;
%ignore gyrf_ar_identify;
%ignore gyrf_ar_get;
%ignore gyrf_ar_get_array;
%ignore gyrf_ar_outlier_indices;
%ignore gyrf_ar_last_error;
%ignore gyrf_allan_create;
%ignore gyrf_allan_destroy;
%ignore gyrf_allan_set_param;
%ignore gyrf_allan_set_taus;
%ignore gyrf_allan_compute;
%ignore gyrf_allan_get_array;
%ignore gyrf_allan_noise;
%ignore gyrf_allan_last_error;
%ignore gyrf_allan_stream_create;
%ignore gyrf_allan_stream_destroy;
%ignore gyrf_allan_stream_push;
%ignore gyrf_allan_stream_result;
%ignore gyrf_allan_fit_get;
%ignore gyrf_allan_noise_bound;
%ignore gyrf_allan_stream_analyze;
%ignore gyrf_create;
%ignore gyrf_destroy;
%ignore gyrf_set_param;
%ignore gyrf_reset;
%ignore gyrf_push_sample;
%ignore gyrf_push_block;
%ignore gyrf_estimate;
%ignore gyrf_last_error;
%ignore gyrf_shape;
%ignore gyrf_state::struct_size;
/* The state-space estimator and the model from Allan terms (0.6) take raw
 * matrices: C and C++ only for now (Python: gyrf.imu_params for the terms). */
%ignore gyrf_create_state_space;
%ignore gyrf_model_from_noise;
%ignore gyrf_noise_model;
%ignore gyrf_method_from_name; /* names are the Python layer's business */
%ignore gyrf_resampler_from_name;

#define GYRF_API
GYRF_STATUS_OF("")
%apply double *OUTPUT { double *lo, double *hi, double *edf, double *low, double *high, double *loglik, double *upper };
%apply int *OUTPUT { int *resolved };
#ifdef SWIGPYTHON
%thread gyrf_ar_kalman_filter;
#endif
%include <gyrf/gyrf-version.h>
%ignore gyrf_normals; /* C and C++ only: Python has numpy's generators */
%include <gyrf/gyrf-common.h>
%include <gyrf/gyrf-ar.h>
%include <gyrf/gyrf-allan.h>
%include <gyrf/gyrf-estimator.h>
/* gyrf-imu.h: its enums and the format table; the handle's calls are
 * Python's capi.imu_* helpers (python-arrays.i), which own buffers and
 * strings. */
%ignore gyrf_imu_create;
%ignore gyrf_imu_destroy;
%ignore gyrf_imu_set_param;
%ignore gyrf_imu_set_record;
%ignore gyrf_imu_add_axis;
%ignore gyrf_imu_axis_count;
%ignore gyrf_imu_get_axis;
%ignore gyrf_imu_axis_array;
%ignore gyrf_imu_chosen;
%ignore gyrf_imu_warnings;
%ignore gyrf_imu_report;
%ignore gyrf_imu_write;
%ignore gyrf_imu_last_error;
%ignore gyrf_imu_record;
%ignore gyrf_imu_estimate;
%ignore gyrf_imu_axis;
%ignore gyrf_imu_value;
%include <gyrf/gyrf-imu.h>
/* gyrf-lot.h: its enums; the handle's calls are capi.lot_* (python-arrays.i). */
%ignore gyrf_lot_create;
%ignore gyrf_lot_destroy;
%ignore gyrf_lot_read_limits;
%ignore gyrf_lot_read_limits_text;
%ignore gyrf_lot_limit;
%ignore gyrf_lot_add_row;
%ignore gyrf_lot_add_imu;
%ignore gyrf_lot_judge;
%ignore gyrf_lot_map_axis;
%ignore gyrf_lot_add_curve;
%ignore gyrf_lot_report;
%ignore gyrf_lot_get_verdict;
%ignore gyrf_lot_text;
%ignore gyrf_lot_last_error;
%ignore gyrf_lot_row;
%ignore gyrf_lot_term;
%include <gyrf/gyrf-lot.h>
/* gyrf-monitor.h: Python's gyrf.Monitor over capi.monitor_* (python-arrays.i). */
%ignore gyrf_monitor_create;
%ignore gyrf_monitor_create_json;
%ignore gyrf_monitor_open_error;
%ignore gyrf_monitor_axes;
%ignore gyrf_monitor_axis_name;
%ignore gyrf_monitor_push;
%ignore gyrf_monitor_push_block;
%ignore gyrf_monitor_set_moving;
%ignore gyrf_monitor_windows;
%ignore gyrf_monitor_report;
%ignore gyrf_monitor_take_events;
%ignore gyrf_monitor_worst;
%ignore gyrf_monitor_last_error;
%ignore gyrf_monitor_destroy;
%ignore gyrf_monitor_axis;
%ignore gyrf_monitor_config;
%ignore gyrf_monitor_axis_report;
%ignore gyrf_monitor_event;
%include <gyrf/gyrf-monitor.h>
/* gyrf-source.h's bag format table and sniffer (the rest of the sources is
 * read through capi.read_source). */
%apply int *OUTPUT { int *format };
const char *gyrf_bag_format_name(int index);
const char *gyrf_bag_format_description(int index);
int gyrf_bag_format_built(int index);
gyrf_status gyrf_bag_probe(const char *path, int *format);
#define GYRF_BAG_NONE (-1)
#define GYRF_BAG_FOLDER (-2)

/* ---- Handles as classes --------------------------------------------------- */

struct gyrf_ar {};
struct gyrf_allan {};
struct gyrf_allan_stream {};
struct gyrf_estimator {};


#ifdef SWIGPYTHON
%thread gyrf_ar::identify;
#endif
%extend gyrf_ar {
    GYRF_STATUS_OF(gyrf_ar_last_error(arg1))
    gyrf_ar();
    ~gyrf_ar();
    gyrf_status set_param(gyrf_ar_param key, double value);
    gyrf_status get_param(gyrf_ar_param key, double *value);
    gyrf_status identify(const double *x, size_t n, double rate_hz);
    gyrf_status get(gyrf_ar_value key, double *value);
    gyrf_status get_array(gyrf_ar_array key, double *out, size_t capacity, size_t *count);
    gyrf_status outlier_indices(size_t *out, size_t capacity, size_t *count);
    const char *last_error();
}

#ifdef SWIGPYTHON
%thread gyrf_allan::compute;
#endif
%extend gyrf_allan {
    GYRF_STATUS_OF(gyrf_allan_last_error(arg1))
    gyrf_allan();
    ~gyrf_allan();
    gyrf_status set_param(gyrf_allan_param key, double value);
    gyrf_status set_taus(const double *x, size_t n);
    gyrf_status compute(const double *x, size_t n, double rate_hz);
    gyrf_status get_array(gyrf_allan_array key, double *out, size_t capacity, size_t *count);
    gyrf_status noise(gyrf_noise_method method, gyrf_noise_term term, double *value, double *sigma);
    gyrf_status fit_get(gyrf_allan_fit_key key, double *value);
    gyrf_status noise_bound(gyrf_noise_term term, int *resolved, double *upper);
    const char *last_error();
}

#ifdef SWIGPYTHON
%thread gyrf_allan_stream::push;
#endif
%extend gyrf_allan_stream {
    GYRF_STATUS_OF("")
    gyrf_allan_stream(double rate_hz, unsigned max_octave);
    ~gyrf_allan_stream();
    gyrf_status push(const double *x, size_t n);
    gyrf_status result(double *tau, double *dev, double *terms, size_t capacity, size_t *count);
    gyrf_status analyze(gyrf_allan *a);
}

#ifdef SWIGPYTHON
%thread gyrf_estimator::push_block;
#endif
%extend gyrf_estimator {
    GYRF_STATUS_OF(gyrf_last_error(arg1))
    gyrf_estimator(gyrf_method method, const double *coef, size_t axes, size_t p, const double *var_w,
                   size_t n_var_w, const double *var_v, size_t n_var_v, double rate_hz, int force_nonstationary);
    ~gyrf_estimator();
    gyrf_status set_param(gyrf_param key, double value);
    gyrf_status reset();
    gyrf_status push_sample(double t_s, const double *one_value_per_axis);
    gyrf_status push_block(const double *rows_by_axes, size_t n, double *drift_out);
    gyrf_status estimate(size_t axis, gyrf_state *out);
    gyrf_status shape(gyrf_method *method, size_t *axes, size_t *order);
    const char *last_error();
}
