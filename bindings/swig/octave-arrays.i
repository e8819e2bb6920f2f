/* Octave part of gyrf.i: numeric arrays in (any shape, read in column-major
 * order; matrices where rows are meant, e.g. coef axes x p, are read by rows),
 * column vectors and matrices out. Errors are Octave errors whose text starts
 * with SWIG's class (ValueError, MemoryError, IOError, RuntimeError) and then
 * carries the library's message. */

%{
#include <vector>

static int gyrf_oct_code(gyrf_status st)
{
    switch (st) {
    case GYRF_E_INVALID_ARG:
    case GYRF_E_BAD_DATA:
    case GYRF_E_NOT_ENOUGH_DATA: return SWIG_ValueError;
    case GYRF_E_NO_MEMORY: return SWIG_MemoryError;
    case GYRF_E_IO: return SWIG_IOError;
    default: return SWIG_RuntimeError;
    }
}

/* A numeric octave value as a flat vector (column-major), or false. */
static bool gyrf_oct_values(const octave_value &v, std::vector<double> &out)
{
    if (!v.isnumeric() || v.iscomplex())
        return false;
    const NDArray a = v.array_value();
    out.assign(a.data(), a.data() + a.numel());
    return true;
}

static octave_value gyrf_oct_column(const double *p, size_t n)
{
    Matrix m(static_cast<octave_idx_type>(n), 1);
    for (size_t i = 0; i < n; ++i)
        m(static_cast<octave_idx_type>(i), 0) = p[i];
    return octave_value(m);
}
%}

#define GYRF_RAISE(st, msg) SWIG_exception_fail(gyrf_oct_code(st), (msg))
#define GYRF_VOID_RESULT $result = octave_value()

%typemap(in) (const double *x, size_t n) (std::vector<double> buf), (const double *y, size_t n) (std::vector<double> buf),
             (const double *coef, size_t p) (std::vector<double> buf),
             (const double *var_w, size_t n_var_w) (std::vector<double> buf),
             (const double *var_v, size_t n_var_v) (std::vector<double> buf) {
    if (!gyrf_oct_values($input, buf))
        SWIG_exception_fail(SWIG_TypeError, "expected a real numeric array");
    $1 = buf.data();
    $2 = buf.size();
}

/* coef: axes x p, one model per row. */
%typemap(in) (const double *coef, size_t axes, size_t p) (std::vector<double> buf) {
    if (!$input.isnumeric() || $input.iscomplex())
        SWIG_exception_fail(SWIG_TypeError, "coef must be a real axes x p matrix");
    const Matrix m = $input.matrix_value();
    $2 = static_cast<size_t>(m.rows());
    $3 = static_cast<size_t>(m.cols());
    buf.resize($2 * $3);
    for (size_t i = 0; i < $2; ++i)
        for (size_t j = 0; j < $3; ++j)
            buf[i * $3 + j] = m(static_cast<octave_idx_type>(i), static_cast<octave_idx_type>(j));
    $1 = buf.data();
}

/* One result array by the two-call idiom (the wrapper's symbol name is the C function's). */
%typemap(in, numinputs=0) (double *out, size_t capacity, size_t *count) (std::vector<double> buf, size_t count = 0) {
    $1 = NULL;
    $2 = 0;
    $3 = &count;
}
%typemap(check) (double *out, size_t capacity, size_t *count) {
    if ($symname(arg1, arg2, NULL, 0, &count$argnum) == GYRF_OK) {
        buf$argnum.resize(count$argnum);
        $1 = buf$argnum.data();
        $2 = count$argnum;
    }
}
%typemap(argout) (double *out, size_t capacity, size_t *count) {
    $result = SWIG_AppendOutput($result, gyrf_oct_column(buf$argnum.data(), count$argnum));
}

%typemap(in, numinputs=0) (size_t *out, size_t capacity, size_t *count) (std::vector<size_t> buf, size_t count = 0) {
    $1 = NULL;
    $2 = 0;
    $3 = &count;
}
%typemap(check) (size_t *out, size_t capacity, size_t *count) {
    if ($symname(arg1, NULL, 0, &count$argnum) == GYRF_OK) {
        buf$argnum.resize(count$argnum);
        $1 = buf$argnum.data();
        $2 = count$argnum;
    }
}
%typemap(argout) (size_t *out, size_t capacity, size_t *count) {
    std::vector<double> d(buf$argnum.begin(), buf$argnum.begin() + static_cast<std::ptrdiff_t>(count$argnum));
    $result = SWIG_AppendOutput($result, gyrf_oct_column(d.data(), d.size()));
}

%typemap(in, numinputs=0) (double *tau, double *dev, double *terms, size_t capacity, size_t *count)
    (std::vector<double> t, std::vector<double> d, std::vector<double> c, size_t count = 0) {
    $1 = $2 = $3 = NULL;
    $4 = 0;
    $5 = &count;
}
%typemap(check) (double *tau, double *dev, double *terms, size_t capacity, size_t *count) {
    if (gyrf_allan_stream_result(arg1, NULL, NULL, NULL, 0, &count$argnum) == GYRF_OK) {
        t$argnum.resize(count$argnum);
        d$argnum.resize(count$argnum);
        c$argnum.resize(count$argnum);
        $1 = t$argnum.data();
        $2 = d$argnum.data();
        $3 = c$argnum.data();
        $4 = count$argnum;
    }
}
%typemap(argout) (double *tau, double *dev, double *terms, size_t capacity, size_t *count) {
    $result = SWIG_AppendOutput($result, gyrf_oct_column(t$argnum.data(), count$argnum));
    $result = SWIG_AppendOutput($result, gyrf_oct_column(d$argnum.data(), count$argnum));
    $result = SWIG_AppendOutput($result, gyrf_oct_column(c$argnum.data(), count$argnum));
}

%typemap(in) const double *one_value_per_axis (std::vector<double> buf) {
    if (!gyrf_oct_values($input, buf) || buf.size() != gyrf_swig_axes(arg1))
        SWIG_exception_fail(SWIG_ValueError, "push_sample needs one real value per axis");
    $1 = buf.data();
}

/* A block: n x axes (a vector when there is one axis); the drift comes back n x axes. */
%typemap(in) (const double *rows_by_axes, size_t n) (std::vector<double> buf, size_t block_axes = 0) {
    if (!$input.isnumeric() || $input.iscomplex())
        SWIG_exception_fail(SWIG_TypeError, "push_block needs a real n x axes matrix");
    block_axes = gyrf_swig_axes(arg1);
    Matrix m = $input.matrix_value();
    if (block_axes == 1 && m.rows() == 1)
        m = m.transpose();
    if (static_cast<size_t>(m.cols()) != block_axes)
        SWIG_exception_fail(SWIG_ValueError, "push_block needs an n x axes matrix");
    $2 = static_cast<size_t>(m.rows());
    buf.resize($2 * block_axes);
    for (size_t i = 0; i < $2; ++i)
        for (size_t j = 0; j < block_axes; ++j)
            buf[i * block_axes + j] = m(static_cast<octave_idx_type>(i), static_cast<octave_idx_type>(j));
    $1 = buf.data();
}
%typemap(in, numinputs=0) double *drift_out (std::vector<double> buf) { $1 = NULL; }
%typemap(check) double *drift_out {
    buf$argnum.resize(arg3 * gyrf_swig_axes(arg1));
    $1 = buf$argnum.data();
}
%typemap(argout) double *drift_out {
    const size_t axes = gyrf_swig_axes(arg1);
    Matrix m(static_cast<octave_idx_type>(arg3), static_cast<octave_idx_type>(axes));
    for (size_t i = 0; i < arg3; ++i)
        for (size_t j = 0; j < axes; ++j)
            m(static_cast<octave_idx_type>(i), static_cast<octave_idx_type>(j)) = buf$argnum[i * axes + j];
    $result = SWIG_AppendOutput($result, octave_value(m));
}

%typemap(in, numinputs=0) gyrf_state *out (gyrf_state state) {
    memset(&state, 0, sizeof state);
    state.struct_size = sizeof state;
    $1 = &state;
}
%typemap(argout) gyrf_state *out {
    gyrf_state *copy = new gyrf_state(*$1);
    $result = SWIG_AppendOutput($result, SWIG_NewPointerObj(copy, $1_descriptor, SWIG_POINTER_OWN));
}

%typemap(in, numinputs=0) double *z (std::vector<double> buf), double *z_sd (std::vector<double> buf) { $1 = NULL; }
%typemap(check) double *z, double *z_sd {
    buf$argnum.resize(arg6);
    $1 = buf$argnum.data();
}
%typemap(argout) double *z, double *z_sd {
    $result = SWIG_AppendOutput($result, gyrf_oct_column(buf$argnum.data(), buf$argnum.size()));
}

%typemap(in, numinputs=0) double *A (std::vector<double> buf), double *Q (std::vector<double> buf),
                          double *C (std::vector<double> buf) { $1 = NULL; }
%typemap(check) double *A, double *Q {
    buf$argnum.resize(arg2 * arg2);
    $1 = buf$argnum.data();
}
%typemap(check) double *C {
    buf$argnum.resize(arg2);
    $1 = buf$argnum.data();
}
%typemap(argout) double *A, double *Q {
    Matrix m(static_cast<octave_idx_type>(arg2), static_cast<octave_idx_type>(arg2));
    for (size_t i = 0; i < arg2; ++i)
        for (size_t j = 0; j < arg2; ++j)
            m(static_cast<octave_idx_type>(i), static_cast<octave_idx_type>(j)) = buf$argnum[i * arg2 + j];
    $result = SWIG_AppendOutput($result, octave_value(m));
}
%typemap(argout) double *C {
    $result = SWIG_AppendOutput($result, gyrf_oct_column(buf$argnum.data(), buf$argnum.size()));
}

%typemap(in, numinputs=0) gyrf_method *method (gyrf_method temp) { temp = GYRF_METHOD_KF; $1 = &temp; }
%typemap(argout) gyrf_method *method { $result = SWIG_AppendOutput($result, octave_value(static_cast<double>(*$1))); }
