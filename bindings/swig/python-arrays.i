/* Python part of gyrf.i: numpy arrays in and out, exceptions by status.
 * Arrays passed in may be of any dtype and layout numpy can convert to a
 * contiguous float64 array (a copy is made only when needed); arrays handed
 * out are new numpy arrays owned by Python. */


#define GYRF_RAISE(st, msg) do { gyrf_py_raise((st), (msg)); SWIG_fail; } while (0)
#define GYRF_VOID_RESULT $result = SWIG_Py_Void()

%{
#define SWIG_FILE_WITH_INIT
%}
%include "numpy.i"
%{
static PyObject *gyrf_py_error = NULL;      /* gyrf.Error(RuntimeError) */
static PyObject *gyrf_py_data_error = NULL; /* gyrf.DataError(gyrf.Error, ValueError) */

/* Raise the exception class of a status (docs/bindings.md lists the mapping):
 * invalid argument -> ValueError, no memory -> MemoryError, I/O -> OSError,
 * bad or too little data -> gyrf.DataError (also a ValueError), the rest ->
 * gyrf.Error. The instance carries .status (the gyrf_status value). */
static void gyrf_py_raise(gyrf_status st, const char *message)
{
    PyObject *cls = gyrf_py_error;
    switch (st) {
    case GYRF_E_INVALID_ARG: cls = PyExc_ValueError; break;
    case GYRF_E_NO_MEMORY: cls = PyExc_MemoryError; break;
    case GYRF_E_IO: cls = PyExc_OSError; break;
    case GYRF_E_BAD_DATA:
    case GYRF_E_NOT_ENOUGH_DATA: cls = gyrf_py_data_error; break;
    default: break;
    }
    /* A message naming a file whose name is not UTF-8 keeps its bytes as
     * Python keeps such names (os.fsdecode: surrogateescape). */
    PyObject *text = PyUnicode_DecodeUTF8(message, (Py_ssize_t)strlen(message), "surrogateescape");
    if (text == NULL)
        return;
    PyObject *exc = PyObject_CallFunctionObjArgs(cls, text, NULL);
    Py_DECREF(text);
    if (exc == NULL)
        return; /* the call's own error stands */
    PyObject *code = PyLong_FromLong((long)st);
    if (code) {
        PyObject_SetAttrString(exc, "status", code);
        Py_DECREF(code);
    }
    PyErr_SetObject(cls, exc);
    Py_DECREF(exc);
}

/* A new float64 (or uintp) numpy array of n elements, or NULL with an error set. */
static PyArrayObject *gyrf_py_new_vector(size_t n, int typenum)
{
    npy_intp dims[1] = {(npy_intp)n};
    return (PyArrayObject *)PyArray_SimpleNew(1, dims, typenum);
}
%}
%init %{
    import_array();
    gyrf_py_error = PyErr_NewExceptionWithDoc("gyrf.Error",
        "A libgyrf error that is neither a bad argument, bad data, lack of memory nor I/O "
        "(numerical failure, wrong state, unsupported, internal). .status is the gyrf_status.",
        PyExc_RuntimeError, NULL);
    {
        PyObject *bases = PyTuple_Pack(2, gyrf_py_error, PyExc_ValueError);
        gyrf_py_data_error = PyErr_NewExceptionWithDoc("gyrf.DataError",
            "The data were rejected: a non-finite sample (the message names its index) or too few "
            "samples. Both a gyrf.Error and a ValueError.", bases, NULL);
        Py_XDECREF(bases);
    }
    PyDict_SetItemString(d, "Error", gyrf_py_error);
    PyDict_SetItemString(d, "DataError", gyrf_py_data_error);
%}

/* numpy.i's typemaps with size_t counts (its default dimension type is int). */
%numpy_typemaps(double, NPY_DOUBLE, size_t)

%apply (double *IN_ARRAY1, size_t DIM1) {
    (const double *x, size_t n), (const double *y, size_t n), (const double *coef, size_t p),
    (const double *var_w, size_t n_var_w), (const double *var_v, size_t n_var_v)
};
%apply (double *IN_ARRAY2, size_t DIM1, size_t DIM2) { (const double *coef, size_t axes, size_t p) };

/* One result array by the two-call idiom: the first call (NULL, 0) sizes it.
 * The wrapper's symbol name is the C function's (gyrf_allan_get_array, ...). */
%typemap(in, numinputs=0) (double *out, size_t capacity, size_t *count) (PyArrayObject *array = NULL, size_t count = 0) {
    $1 = NULL;
    $2 = 0;
    $3 = &count;
}
%typemap(check) (double *out, size_t capacity, size_t *count) {
    if ($symname(arg1, arg2, NULL, 0, &count$argnum) == GYRF_OK) {
        array$argnum = gyrf_py_new_vector(count$argnum, NPY_DOUBLE);
        if (!array$argnum) SWIG_fail;
        $1 = (double *)PyArray_DATA(array$argnum);
        $2 = count$argnum;
    }
}
%typemap(argout) (double *out, size_t capacity, size_t *count) {
    $result = SWIG_Python_AppendOutput($result, (PyObject *)array$argnum);
    array$argnum = NULL;
}
%typemap(freearg) (double *out, size_t capacity, size_t *count) { Py_XDECREF(array$argnum); }

%typemap(in, numinputs=0) (size_t *out, size_t capacity, size_t *count) (PyArrayObject *array = NULL, size_t count = 0) {
    $1 = NULL;
    $2 = 0;
    $3 = &count;
}
%typemap(check) (size_t *out, size_t capacity, size_t *count) {
    if ($symname(arg1, NULL, 0, &count$argnum) == GYRF_OK) {
        array$argnum = gyrf_py_new_vector(count$argnum, NPY_UINTP);
        if (!array$argnum) SWIG_fail;
        $1 = (size_t *)PyArray_DATA(array$argnum);
        $2 = count$argnum;
    }
}
%typemap(argout) (size_t *out, size_t capacity, size_t *count) {
    $result = SWIG_Python_AppendOutput($result, (PyObject *)array$argnum);
    array$argnum = NULL;
}
%typemap(freearg) (size_t *out, size_t capacity, size_t *count) { Py_XDECREF(array$argnum); }

/* Streaming Allan result: tau, dev and term counts, three arrays of one size. */
%typemap(in, numinputs=0) (double *tau, double *dev, double *terms, size_t capacity, size_t *count)
    (PyArrayObject *a_tau = NULL, PyArrayObject *a_dev = NULL, PyArrayObject *a_terms = NULL, size_t count = 0) {
    $1 = $2 = $3 = NULL;
    $4 = 0;
    $5 = &count;
}
%typemap(check) (double *tau, double *dev, double *terms, size_t capacity, size_t *count) {
    if (gyrf_allan_stream_result(arg1, NULL, NULL, NULL, 0, &count$argnum) == GYRF_OK) {
        a_tau$argnum = gyrf_py_new_vector(count$argnum, NPY_DOUBLE);
        a_dev$argnum = gyrf_py_new_vector(count$argnum, NPY_DOUBLE);
        a_terms$argnum = gyrf_py_new_vector(count$argnum, NPY_DOUBLE);
        if (!a_tau$argnum || !a_dev$argnum || !a_terms$argnum) SWIG_fail;
        $1 = (double *)PyArray_DATA(a_tau$argnum);
        $2 = (double *)PyArray_DATA(a_dev$argnum);
        $3 = (double *)PyArray_DATA(a_terms$argnum);
        $4 = count$argnum;
    }
}
%typemap(argout) (double *tau, double *dev, double *terms, size_t capacity, size_t *count) {
    $result = SWIG_Python_AppendOutput($result, (PyObject *)a_tau$argnum);
    $result = SWIG_Python_AppendOutput($result, (PyObject *)a_dev$argnum);
    $result = SWIG_Python_AppendOutput($result, (PyObject *)a_terms$argnum);
    a_tau$argnum = a_dev$argnum = a_terms$argnum = NULL;
}
%typemap(freearg) (double *tau, double *dev, double *terms, size_t capacity, size_t *count) {
    Py_XDECREF(a_tau$argnum); Py_XDECREF(a_dev$argnum); Py_XDECREF(a_terms$argnum);
}

/* One sample of every axis: a sequence of exactly axes numbers. */
%typemap(in) const double *one_value_per_axis (PyArrayObject *array = NULL, int is_new = 0) {
    array = obj_to_array_contiguous_allow_conversion($input, NPY_DOUBLE, &is_new);
    if (!array || !require_dimensions(array, 1)) SWIG_fail;
    if ((size_t)PyArray_DIM(array, 0) != gyrf_swig_axes(arg1)) {
        PyErr_Format(PyExc_ValueError, "push_sample needs one value per axis (%zu), got %zd",
                     gyrf_swig_axes(arg1), (Py_ssize_t)PyArray_DIM(array, 0));
        SWIG_fail;
    }
    $1 = ($1_ltype)PyArray_DATA(array);
}
%typemap(freearg) const double *one_value_per_axis { if (is_new$argnum && array$argnum) { Py_DECREF(array$argnum); } }

/* A block: n x axes (or n when there is one axis); the drift comes back in the
 * same shape. */
%typemap(in) (const double *rows_by_axes, size_t n) (PyArrayObject *block_array = NULL, int block_is_new = 0) {
    block_array = obj_to_array_contiguous_allow_conversion($input, NPY_DOUBLE, &block_is_new);
    if (!block_array) SWIG_fail;
    const size_t axes = gyrf_swig_axes(arg1);
    const int nd = PyArray_NDIM(block_array);
    if (!((nd == 2 && (size_t)PyArray_DIM(block_array, 1) == axes) || (nd == 1 && axes == 1))) {
        PyErr_Format(PyExc_ValueError, "push_block needs an array of shape (n, %zu)%s", axes,
                     axes == 1 ? " or (n,)" : "");
        SWIG_fail;
    }
    $1 = ($1_ltype)PyArray_DATA(block_array);
    $2 = (size_t)PyArray_DIM(block_array, 0);
}
%typemap(freearg) (const double *rows_by_axes, size_t n) { if (block_is_new$argnum && block_array$argnum) { Py_DECREF(block_array$argnum); } }
%typemap(in, numinputs=0) double *drift_out (PyArrayObject *out = NULL) { $1 = NULL; }
%typemap(check) double *drift_out {
    out$argnum = (PyArrayObject *)PyArray_NewLikeArray(block_array2, NPY_CORDER, NULL, 0);
    if (!out$argnum) SWIG_fail;
    $1 = (double *)PyArray_DATA(out$argnum);
}
%typemap(argout) double *drift_out {
    $result = SWIG_Python_AppendOutput($result, (PyObject *)out$argnum);
    out$argnum = NULL;
}
%typemap(freearg) double *drift_out { Py_XDECREF(out$argnum); }

/* gyrf_estimate: a gyrf_state object (a copy, owned by Python). */
%typemap(in, numinputs=0) gyrf_state *out (gyrf_state state) {
    memset(&state, 0, sizeof state);
    state.struct_size = sizeof state;
    $1 = &state;
}
%typemap(argout) gyrf_state *out {
    gyrf_state *copy = (gyrf_state *)malloc(sizeof *copy);
    if (!copy) { PyErr_NoMemory(); SWIG_fail; }
    *copy = *$1;
    $result = SWIG_Python_AppendOutput($result, SWIG_NewPointerObj(copy, $1_descriptor, SWIG_POINTER_OWN));
}

/* Kalman filter outputs: n values each, n being the y length (argument 6). */
%typemap(in, numinputs=0) double *z (PyArrayObject *array = NULL), double *z_sd (PyArrayObject *array = NULL) { $1 = NULL; }
%typemap(check) double *z, double *z_sd {
    array$argnum = gyrf_py_new_vector(arg6, NPY_DOUBLE);
    if (!array$argnum) SWIG_fail;
    $1 = (double *)PyArray_DATA(array$argnum);
}
%typemap(argout) double *z, double *z_sd {
    $result = SWIG_Python_AppendOutput($result, (PyObject *)array$argnum);
    array$argnum = NULL;
}
%typemap(freearg) double *z, double *z_sd { Py_XDECREF(array$argnum); }

/* State-space matrices: A and Q p x p, C p (p is argument 2). */
%typemap(in, numinputs=0) double *A (PyArrayObject *array = NULL), double *Q (PyArrayObject *array = NULL),
                          double *C (PyArrayObject *array = NULL) { $1 = NULL; }
%typemap(check) double *A, double *Q {
    npy_intp dims[2] = {(npy_intp)arg2, (npy_intp)arg2};
    array$argnum = (PyArrayObject *)PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (!array$argnum) SWIG_fail;
    $1 = (double *)PyArray_DATA(array$argnum);
}
%typemap(check) double *C {
    array$argnum = gyrf_py_new_vector(arg2, NPY_DOUBLE);
    if (!array$argnum) SWIG_fail;
    $1 = (double *)PyArray_DATA(array$argnum);
}
%typemap(argout) double *A, double *Q, double *C {
    $result = SWIG_Python_AppendOutput($result, (PyObject *)array$argnum);
    array$argnum = NULL;
}
%typemap(freearg) double *A, double *Q, double *C { Py_XDECREF(array$argnum); }

/* gyrf_shape's method, as an int (compare with the GYRF_METHOD_* constants). */
%typemap(in, numinputs=0) gyrf_method *method (gyrf_method temp) { temp = GYRF_METHOD_KF; $1 = &temp; }
%typemap(argout) gyrf_method *method { $result = SWIG_Python_AppendOutput($result, PyLong_FromLong((long)*$1)); }

/* gyrf.capi.read_text(path, columns, time_column, accel_columns, scale,
 * accel_scale, regular_file_only): a text recording through the library's
 * reader (gyrf-recording.h) as a dict: "columns" (names), "accel" (flags),
 * "values" (float64 [rows, columns]), "t" (float64 [rows] or None), "time_column",
 * "rate_hz" (the preamble's, 0 none), "quality" (the stamp grid's dict, or
 * None), "header", "preamble" ([(key, value)]), "notes". path: str, bytes or
 * os.PathLike (PyUnicode_FSConverter: a name that is not UTF-8 keeps its
 * bytes; a NUL in it is a ValueError). Reads with the GIL released; a
 * failure raises the class of its status with the library's message. */
/* Text that names files and their columns (a path, a topic, a header cell):
 * str, its bytes kept where a name is not UTF-8 (surrogateescape, as
 * os.fsdecode gives it), or bytes. */
%typemap(in) const char *file_fs (PyObject *fs_obj = NULL), const char *topic_fs (PyObject *fs_obj = NULL),
             const char *name_fs (PyObject *fs_obj = NULL) {
    if (PyUnicode_Check($input)) {
        fs_obj = PyUnicode_AsEncodedString($input, "utf-8", "surrogateescape");
    } else if (PyBytes_Check($input)) {
        fs_obj = $input;
        Py_INCREF(fs_obj);
    } else {
        PyErr_SetString(PyExc_TypeError, "expected str or bytes");
    }
    if (!fs_obj) SWIG_fail;
    $1 = PyBytes_AS_STRING(fs_obj);
}
%typemap(freearg) const char *file_fs, const char *topic_fs, const char *name_fs { Py_XDECREF(fs_obj$argnum); }

/* gyrf.capi.bag_probe(path): gyrf_bag_probe's format index (GYRF_BAG_NONE,
 * GYRF_BAG_FOLDER or a row of the bag format table) for a str, bytes or
 * os.PathLike path (its bytes as the file system has them). */
%nothread bag_probe;
%inline %{
static PyObject *bag_probe(PyObject *path)
{
    PyObject *encoded = NULL;
    if (!PyUnicode_FSConverter(path, &encoded))
        return NULL;
    int format = GYRF_BAG_NONE;
    const gyrf_status st = gyrf_bag_probe(PyBytes_AS_STRING(encoded), &format);
    Py_DECREF(encoded);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, "gyrf_bag_probe failed");
        return NULL;
    }
    return PyLong_FromLong(format);
}
%}

%nothread read_text;
%inline %{
static PyObject *gyrf_py_text(const char *s)
{
    return PyUnicode_DecodeUTF8(s, (Py_ssize_t)strlen(s), "surrogateescape");
}

static PyObject *read_text(PyObject *path, const char *columns, const char *time_column, const char *accel_columns,
                           double scale, double accel_scale, int regular_file_only)
{
    PyObject *encoded = NULL;
    if (!PyUnicode_FSConverter(path, &encoded))
        return NULL;
    gyrf_recording_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.columns = columns;
    o.time_column = time_column;
    o.accel_columns = accel_columns;
    o.scale = scale;
    o.accel_scale = accel_scale;
    o.regular_file_only = regular_file_only;
    gyrf_recording *r = NULL;
    gyrf_status st;
    const char *bytes = PyBytes_AS_STRING(encoded);
    Py_BEGIN_ALLOW_THREADS
    st = gyrf_recording_open(&r, bytes, &o);
    Py_END_ALLOW_THREADS
    Py_DECREF(encoded);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_recording_open_error());
        return NULL;
    }
    size_t rows = 0, ncol = 0;
    double rate = 0.0;
    int has_time = 0;
    gyrf_recording_info(r, &rows, &ncol, &rate, &has_time);
    PyObject *out = PyDict_New();
    npy_intp dims[2] = {(npy_intp)rows, (npy_intp)ncol};
    PyObject *values = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    PyObject *names = PyList_New((Py_ssize_t)ncol), *accel = PyList_New((Py_ssize_t)ncol);
    if (!out || !values || !names || !accel)
        goto fail;
    for (size_t k = 0; k < ncol; ++k) {
        const char *name = "";
        int is_accel = 0;
        const double *v = NULL;
        gyrf_recording_column(r, k, &name, &is_accel, &v);
        double *dst = (double *)PyArray_DATA((PyArrayObject *)values);
        for (size_t i = 0; i < rows; ++i)
            dst[i * ncol + k] = v[i];
        PyList_SET_ITEM(names, (Py_ssize_t)k, gyrf_py_text(name));
        PyList_SET_ITEM(accel, (Py_ssize_t)k, PyBool_FromLong(is_accel));
    }
    PyDict_SetItemString(out, "columns", names);
    PyDict_SetItemString(out, "accel", accel);
    PyDict_SetItemString(out, "values", values);
    {
        const double *t = NULL;
        const char *tname = "";
        gyrf_recording_time(r, &t, &tname);
        PyObject *tn = gyrf_py_text(tname);
        if (tn) { PyDict_SetItemString(out, "time_column", tn); Py_DECREF(tn); }
        if (t) {
            npy_intp dt[1] = {(npy_intp)rows};
            PyObject *ta = PyArray_SimpleNew(1, dt, NPY_DOUBLE);
            if (!ta)
                goto fail;
            memcpy(PyArray_DATA((PyArrayObject *)ta), t, rows * sizeof *t);
            PyDict_SetItemString(out, "t", ta);
            Py_DECREF(ta);
        } else {
            PyDict_SetItemString(out, "t", Py_None);
        }
        gyrf_stamp_quality q;
        memset(&q, 0, sizeof q);
        q.struct_size = sizeof q;
        if (gyrf_recording_stamp_quality(r, &q, NULL, 0, NULL) == GYRF_OK) {
            PyObject *qd = Py_BuildValue("{s:d,s:K,s:K,s:K,s:d,s:d}", "rate_hz", q.rate_hz, "gaps",
                                         (unsigned long long)q.gaps, "missing_samples", (unsigned long long)q.missing,
                                         "stalls", (unsigned long long)q.stalls, "jitter_max_s", q.jitter_max_s,
                                         "jitter_rms_periods", q.jitter_rms);
            if (!qd)
                goto fail;
            PyDict_SetItemString(out, "quality", qd);
            Py_DECREF(qd);
        } else {
            PyDict_SetItemString(out, "quality", Py_None);
        }
    }
    {
        PyObject *rate_o = PyFloat_FromDouble(rate);
        PyDict_SetItemString(out, "rate_hz", rate_o);
        Py_XDECREF(rate_o);
        size_t cells = 0;
        gyrf_recording_header(r, 0, NULL, &cells);
        PyObject *header = PyList_New((Py_ssize_t)cells);
        for (size_t i = 0; header && i < cells; ++i) {
            const char *name = "";
            gyrf_recording_header(r, i, &name, NULL);
            PyList_SET_ITEM(header, (Py_ssize_t)i, gyrf_py_text(name));
        }
        PyObject *pre = PyList_New(0);
        for (size_t i = 0; pre; ++i) {
            const char *key = NULL, *value = NULL;
            if (gyrf_recording_preamble(r, i, &key, &value) != GYRF_OK)
                break;
            PyObject *kv = Py_BuildValue("(NN)", gyrf_py_text(key), gyrf_py_text(value));
            if (kv) { PyList_Append(pre, kv); Py_DECREF(kv); }
        }
        const char *notes = "";
        gyrf_recording_notes(r, &notes);
        PyObject *no = gyrf_py_text(notes);
        if (!header || !pre || !no) {
            Py_XDECREF(header); Py_XDECREF(pre); Py_XDECREF(no);
            goto fail;
        }
        PyDict_SetItemString(out, "header", header);
        PyDict_SetItemString(out, "preamble", pre);
        PyDict_SetItemString(out, "notes", no);
        Py_DECREF(header); Py_DECREF(pre); Py_DECREF(no);
    }
    Py_DECREF(names);
    Py_DECREF(accel);
    Py_DECREF(values);
    gyrf_recording_close(r);
    return out;
fail:
    Py_XDECREF(out);
    Py_XDECREF(values);
    Py_XDECREF(names);
    Py_XDECREF(accel);
    gyrf_recording_close(r);
    if (!PyErr_Occurred())
        PyErr_NoMemory();
    return NULL;
}
%}

/* gyrf.capi.lot_units(inputs): the units of a lot as the library finds them
 * (gyrf_lot_units): inputs a list of (path, as_recording) with path str,
 * bytes or os.PathLike; returns ([(path, name)], notes) with str that keep a
 * name's bytes (surrogateescape). A failure raises the class of its status. */
%nothread lot_units;
%inline %{
static PyObject *lot_units(PyObject *inputs)
{
    PyObject *seq = PySequence_Fast(inputs, "lot_units: a list of (path, as_recording)");
    if (!seq)
        return NULL;
    gyrf_lot_units *u = NULL;
    if (gyrf_lot_units_create(&u) != GYRF_OK) {
        Py_DECREF(seq);
        return PyErr_NoMemory();
    }
    PyObject *result = NULL;
    for (Py_ssize_t i = 0; i < PySequence_Fast_GET_SIZE(seq); ++i) {
        PyObject *item = PySequence_Fast_GET_ITEM(seq, i), *path = NULL, *encoded = NULL;
        int as_recording = 0;
        if (!PyArg_ParseTuple(item, "Op", &path, &as_recording) || !PyUnicode_FSConverter(path, &encoded))
            goto done;
        gyrf_status st = gyrf_lot_units_add(u, PyBytes_AS_STRING(encoded), as_recording);
        Py_DECREF(encoded);
        if (st != GYRF_OK) {
            gyrf_py_raise(st, gyrf_lot_units_last_error(u));
            goto done;
        }
    }
    {
        size_t n = 0;
        gyrf_lot_units_count(u, &n);
        PyObject *list = PyList_New((Py_ssize_t)n);
        for (size_t i = 0; list && i < n; ++i) {
            const char *path = "", *name = "";
            gyrf_lot_units_get(u, i, &path, &name);
            PyList_SET_ITEM(list, (Py_ssize_t)i, Py_BuildValue("(NN)", gyrf_py_text(path), gyrf_py_text(name)));
        }
        const char *notes = "";
        gyrf_lot_units_notes(u, &notes);
        if (list)
            result = Py_BuildValue("(NN)", list, gyrf_py_text(notes));
    }
done:
    gyrf_lot_units_destroy(u);
    Py_DECREF(seq);
    return result;
}
%}


/* gyrf.capi.read_source(uri): every sample of a "bag:" source (or any source
 * that ends) as (t_ns int64[n], values float64[n, axes], channel names,
 * channel units, (gaps, lost, stamps back, stamps repeated, the stamp grid's
 * rate in Hz, its stalls), the source's notes (gyrf_source_notes: lines
 * where the bag's index disagreed with what was read)). Reads in blocks
 * through gyrf_source_read_ns with the GIL released; an error raises with the
 * source's message. uri: str (a path that is not UTF-8 kept as os.fsdecode
 * keeps it) or bytes. (It releases the GIL itself: SWIG must not.) */
%nothread read_source;
%inline %{
static PyObject *read_source(PyObject *uri_object)
{
    gyrf_source *s = NULL;
    gyrf_status st;
    PyObject *encoded = NULL; /* str (a path's bytes kept: surrogateescape) or bytes */
    if (!PyUnicode_FSConverter(uri_object, &encoded))
        return NULL;
    const char *uri = PyBytes_AS_STRING(encoded);
    Py_BEGIN_ALLOW_THREADS
    st = gyrf_source_open(&s, uri);
    Py_END_ALLOW_THREADS
    Py_DECREF(encoded);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_source_open_error());
        return NULL;
    }
    size_t axes = 0;
    gyrf_source_info(s, &axes, NULL, NULL);
    size_t cap = 1 << 16, n = 0;
    int64_t *t = (int64_t *)malloc(cap * sizeof *t);
    double *v = (double *)malloc(cap * axes * sizeof *v);
    int ended = 0;
    st = GYRF_OK;
    Py_BEGIN_ALLOW_THREADS
    while (t && v && st == GYRF_OK) {
        if (n == cap) {
            cap *= 2;
            int64_t *t2 = (int64_t *)realloc(t, cap * sizeof *t);
            if (t2) t = t2;
            double *v2 = (double *)realloc(v, cap * axes * sizeof *v);
            if (v2) v = v2;
            if (!t2 || !v2) { st = GYRF_E_NO_MEMORY; break; }
        }
        size_t count = 0;
        st = gyrf_source_read_ns(s, t + n, v + n * axes, cap - n, &count, 1000);
        n += count;
        if (st == GYRF_OK && count == 0) {
            gyrf_source_ended(s, &ended);
            if (ended) break;
        }
    }
    Py_END_ALLOW_THREADS
    PyObject *result = NULL;
    if (!t || !v) {
        PyErr_NoMemory();
    } else if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_source_last_error(s));
    } else {
        npy_intp dt[1] = {(npy_intp)n}, dv[2] = {(npy_intp)n, (npy_intp)axes};
        PyObject *ta = PyArray_SimpleNew(1, dt, NPY_INT64), *va = PyArray_SimpleNew(2, dv, NPY_DOUBLE);
        PyObject *names = PyList_New((Py_ssize_t)axes), *units = PyList_New((Py_ssize_t)axes);
        uint64_t gaps = 0, lost = 0, back = 0, dup = 0;
        gyrf_source_stats(s, &gaps, &lost, NULL, NULL);
        gyrf_source_stamp_stats(s, &back, &dup);
        /* The library's grid of the stamps (header.seq where the type has
         * one): its rate and stalls; NaN and 0 where no grid fits. */
        gyrf_stamp_quality q;
        memset(&q, 0, sizeof q);
        q.struct_size = sizeof q;
        if (gyrf_source_stamp_quality(s, &q) != GYRF_OK) {
            q.rate_hz = Py_NAN;
            q.stalls = 0;
        }
        if (ta && va && names && units) {
            memcpy(PyArray_DATA((PyArrayObject *)ta), t, n * sizeof *t);
            memcpy(PyArray_DATA((PyArrayObject *)va), v, n * axes * sizeof *v);
            for (size_t c = 0; c < axes; ++c) {
                const char *name = "", *unit = "";
                gyrf_source_channel(s, c, &name, &unit);
                PyList_SET_ITEM(names, (Py_ssize_t)c, PyUnicode_FromString(name));
                PyList_SET_ITEM(units, (Py_ssize_t)c, PyUnicode_FromString(unit));
            }
            const char *notes = "";
            if (gyrf_source_notes(s, &notes) != GYRF_OK || !notes)
                notes = "";
            result = Py_BuildValue("(NNNN(KKKKdK)N)", ta, va, names, units, (unsigned long long)gaps,
                                   (unsigned long long)lost, (unsigned long long)back, (unsigned long long)dup,
                                   q.rate_hz, (unsigned long long)q.stalls,
                                   PyUnicode_DecodeUTF8(notes, (Py_ssize_t)strlen(notes), "replace"));
        } else {
            Py_XDECREF(ta);
            Py_XDECREF(va);
            Py_XDECREF(names);
            Py_XDECREF(units);
        }
    }
    free(t);
    free(v);
    gyrf_source_close(s);
    return result;
}
%}

/* gyrf.capi.stamp_grid(t_s): the library's sample grid of stamps in seconds
 * (gyrf_stamp_grid_fit_s): a dict of gyrf_stamp_quality's figures; a series
 * no grid fits raises ValueError with the library's reason and the stamp.
 * (It releases the GIL itself: SWIG must not.) */
%nothread stamp_grid;
%inline %{
static PyObject *stamp_grid(const double *x, size_t n)
{
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    gyrf_status st;
    Py_BEGIN_ALLOW_THREADS
    st = gyrf_stamp_grid_fit_s(x, NULL, n, &q, NULL, 0, NULL);
    Py_END_ALLOW_THREADS
    if (st != GYRF_OK) {
        char buf[640];
        snprintf(buf, sizeof buf, "stamp %llu: %s", (unsigned long long)q.fault_index, gyrf_stamp_grid_error());
        gyrf_py_raise(st, buf);
        return NULL;
    }
    return Py_BuildValue("{s:K,s:d,s:d,s:d,s:K,s:d,s:K,s:K,s:K,s:K,s:K,s:K,s:d,s:O,s:O}",
                         "samples", (unsigned long long)q.samples, "rate_hz", q.rate_hz,
                         "jitter_rms_periods", q.jitter_rms, "jitter_max_s", q.jitter_max_s,
                         "late_stamps", (unsigned long long)q.late, "longest_step_s", q.longest_step_s,
                         "gaps", (unsigned long long)q.gaps, "missing_samples", (unsigned long long)q.missing,
                         "largest_gap_samples", (unsigned long long)q.largest_gap,
                         "largest_gap_index", (unsigned long long)q.largest_gap_index,
                         "stalls", (unsigned long long)q.stalls, "stall_periods", (unsigned long long)q.stall_periods,
                         "longest_stall_s", q.longest_stall_s, "host_bursts", q.bursts ? Py_True : Py_False,
                         "sequence_counter", q.sequence ? Py_True : Py_False);
}
%}

/* gyrf.capi.imu_*: the IMU characterisation of gyrf-imu.h for gyrf.imu_params
 * (bindings/python/gyrf/imu.py). A capsule owns the handle (freed with it);
 * every failure raises with the handle's message. imu_set_record fits the
 * library's stamp grid to t_s (n = 0: no stamps) as the gyrf tool does. */
%apply (double *IN_ARRAY1, size_t DIM1) { (const double *t_s, size_t n_t) };
%nothread imu_new;
%nothread imu_set_record;
%nothread imu_add_axis;
%nothread imu_axes;
%nothread imu_chosen;
%nothread imu_write;
%nothread imu_warnings;
%nothread imu_report;
%inline %{
static void gyrf_py_imu_free(PyObject *capsule)
{
    gyrf_imu_destroy((gyrf_imu *)PyCapsule_GetPointer(capsule, "gyrf_imu"));
}

static gyrf_imu *gyrf_py_imu(PyObject *capsule)
{
    return (gyrf_imu *)PyCapsule_GetPointer(capsule, "gyrf_imu"); /* NULL and TypeError for anything else */
}

static PyObject *gyrf_py_imu_fail(gyrf_imu *h, gyrf_status st)
{
    gyrf_py_raise(st, gyrf_imu_last_error(h));
    return NULL;
}

static PyObject *imu_new(int choice, double inflate, double seed, int closed_loop)
{
    gyrf_imu *h = NULL;
    if (gyrf_imu_create(&h) != GYRF_OK)
        return PyErr_NoMemory();
    PyObject *capsule = PyCapsule_New(h, "gyrf_imu", gyrf_py_imu_free);
    if (!capsule) {
        gyrf_imu_destroy(h);
        return NULL;
    }
    const double values[4] = {(double)choice, inflate, seed, (double)closed_loop};
    const gyrf_imu_param keys[4] = {GYRF_IMU_PARAM_CHOICE, GYRF_IMU_PARAM_INFLATE, GYRF_IMU_PARAM_SEED,
                                    GYRF_IMU_PARAM_CLOSED_LOOP};
    for (int i = 0; i < 4; ++i) {
        gyrf_status st = gyrf_imu_set_param(h, keys[i], values[i]);
        if (st != GYRF_OK) {
            gyrf_py_raise(st, gyrf_imu_last_error(h));
            Py_DECREF(capsule);
            return NULL;
        }
    }
    return capsule;
}

static PyObject *imu_set_record(PyObject *capsule, const char *file_fs, const char *topic_fs, double rate_hz,
                                int rate_from_stamps, double sensor_rate_hz, const double *t_s, size_t n_t)
{
    gyrf_imu *h = gyrf_py_imu(capsule);
    if (!h)
        return NULL;
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    if (n_t > 0) {
        gyrf_status st = gyrf_stamp_grid_fit_s(t_s, NULL, n_t, &q, NULL, 0, NULL);
        if (st != GYRF_OK) {
            char buf[640];
            snprintf(buf, sizeof buf, "stamp %llu: %s", (unsigned long long)q.fault_index, gyrf_stamp_grid_error());
            gyrf_py_raise(st, buf);
            return NULL;
        }
        rate_hz = q.rate_hz;
        rate_from_stamps = 1;
    }
    gyrf_imu_record r;
    memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    r.file = file_fs;
    r.topic = topic_fs;
    r.rate_hz = rate_hz;
    r.rate_from_stamps = rate_from_stamps;
    r.sensor_rate_hz = sensor_rate_hz;
    r.stamps = n_t > 0 ? &q : NULL;
    gyrf_status st = gyrf_imu_set_record(h, &r);
    if (st != GYRF_OK)
        return gyrf_py_imu_fail(h, st);
    return PyFloat_FromDouble(rate_hz);
}

static PyObject *imu_add_axis(PyObject *capsule, const char *name_fs, int unit, const double *x, size_t n)
{
    gyrf_imu *h = gyrf_py_imu(capsule);
    if (!h)
        return NULL;
    gyrf_status st;
    Py_BEGIN_ALLOW_THREADS
    st = gyrf_imu_add_axis(h, name_fs, (gyrf_imu_unit)unit, x, n);
    Py_END_ALLOW_THREADS
    if (st != GYRF_OK)
        return gyrf_py_imu_fail(h, st);
    Py_RETURN_NONE;
}

static PyObject *gyrf_py_estimate(const gyrf_imu_estimate *e)
{
    return Py_BuildValue("{s:d,s:d,s:d,s:O}", "value", e->value, "sigma", e->sigma, "upper", e->upper, "resolved",
                         e->resolved ? Py_True : Py_False);
}

/* Every axis as a dict of gyrf_imu_axis's fields and its arrays (SI). */
static PyObject *imu_axes(PyObject *capsule)
{
    gyrf_imu *h = gyrf_py_imu(capsule);
    if (!h)
        return NULL;
    size_t n = 0;
    gyrf_imu_axis_count(h, &n);
    PyObject *list = PyList_New(0);
    static const char *array_names[] = {"tau", "dev", "ci_low", "ci_high", "edf", "model_dev", "simulated_dev"};
    for (size_t i = 0; list && i < n; ++i) {
        gyrf_imu_axis a;
        memset(&a, 0, sizeof a);
        a.struct_size = sizeof a;
        gyrf_imu_get_axis(h, i, &a);
        PyObject *d = Py_BuildValue(
            "{s:N,s:i,s:O,s:d,s:N,s:N,s:N,s:d,s:d,s:d,s:d,s:O,s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:K,s:d,s:O}",
            "name", gyrf_py_text(a.name), "unit", (int)a.unit, "accelerometer", a.accelerometer ? Py_True : Py_False, "to_si", a.to_si,
            "noise_density", gyrf_py_estimate(&a.noise_density), "random_walk", gyrf_py_estimate(&a.random_walk),
            "b_coefficient", gyrf_py_estimate(&a.b_coefficient), "bias_instability", a.bias_instability,
            "bias_instability_low", a.bias_instability_low, "bias_instability_high", a.bias_instability_high,
            "bias_instability_tau", a.bias_instability_tau,
            "bias_instability_resolved", a.bias_instability_resolved ? Py_True : Py_False,
            "fit_median_rel_error", a.fit_median_rel_error, "fit_worst_ratio", a.fit_worst_ratio,
            "fit_chi2_per_dof", a.fit_chi2_per_dof, "fit_tau_min", a.fit_tau_min, "fit_tau_max", a.fit_tau_max,
            "loop_median_rel_error", a.loop_median_rel_error, "loop_worst_ratio", a.loop_worst_ratio,
            "loop_inside_ci", a.loop_inside_ci, "loop_points", (unsigned long long)a.loop_points,
            "hours_for_random_walk_20pct", a.hours_for_random_walk_20pct,
            "hours_is_lower_bound", a.hours_is_lower_bound ? Py_True : Py_False);
        for (int k = 0; d && k < 7; ++k) {
            size_t count = 0;
            gyrf_imu_axis_array(h, i, (gyrf_imu_array)k, NULL, 0, &count);
            PyArrayObject *v = gyrf_py_new_vector(count, NPY_DOUBLE);
            if (!v) {
                Py_CLEAR(d);
                break;
            }
            gyrf_imu_axis_array(h, i, (gyrf_imu_array)k, (double *)PyArray_DATA(v), count, &count);
            PyDict_SetItemString(d, array_names[k], (PyObject *)v);
            Py_DECREF(v);
        }
        if (!d || PyList_Append(list, d) != 0)
            Py_CLEAR(list);
        Py_XDECREF(d);
    }
    return list;
}

static PyObject *imu_chosen(PyObject *capsule, int sensor, int term, int choice)
{
    gyrf_imu *h = gyrf_py_imu(capsule);
    if (!h)
        return NULL;
    gyrf_imu_value v;
    memset(&v, 0, sizeof v);
    v.struct_size = sizeof v;
    gyrf_status st = gyrf_imu_chosen(h, (gyrf_imu_sensor)sensor, (gyrf_imu_term)term, (gyrf_imu_choice)choice, &v);
    if (st != GYRF_OK)
        return gyrf_py_imu_fail(h, st);
    return Py_BuildValue("{s:d,s:d,s:O,s:s}", "value", v.value, "sigma", v.sigma, "resolved",
                         v.resolved ? Py_True : Py_False, "from", v.from);
}

/* The text of a format (gyrf_imu_write) or the warnings, as str. */
static PyObject *gyrf_py_imu_text(gyrf_imu *h, const char *format)
{
    size_t length = 0;
    gyrf_status st = format ? gyrf_imu_write(h, format, NULL, 0, &length) : gyrf_imu_warnings(h, NULL, 0, &length);
    if (st != GYRF_OK)
        return gyrf_py_imu_fail(h, st);
    char *text = (char *)malloc(length + 1);
    if (!text)
        return PyErr_NoMemory();
    st = format ? gyrf_imu_write(h, format, text, length + 1, &length) : gyrf_imu_warnings(h, text, length + 1, &length);
    PyObject *result = st == GYRF_OK ? PyUnicode_DecodeUTF8(text, (Py_ssize_t)length, "replace") : gyrf_py_imu_fail(h, st);
    free(text);
    return result;
}

static PyObject *imu_write(PyObject *capsule, const char *format)
{
    gyrf_imu *h = gyrf_py_imu(capsule);
    return h ? gyrf_py_imu_text(h, format) : NULL;
}

static PyObject *imu_warnings(PyObject *capsule)
{
    gyrf_imu *h = gyrf_py_imu(capsule);
    return h ? gyrf_py_imu_text(h, NULL) : NULL;
}

/* The report page (gyrf_imu_report) as str; title None: the library's. */
static PyObject *imu_report(PyObject *capsule, const char *title)
{
    gyrf_imu *h = gyrf_py_imu(capsule);
    if (!h)
        return NULL;
    size_t length = 0;
    gyrf_status st = gyrf_imu_report(h, title, NULL, 0, &length);
    if (st != GYRF_OK)
        return gyrf_py_imu_fail(h, st);
    char *text = (char *)malloc(length + 1);
    if (!text)
        return PyErr_NoMemory();
    st = gyrf_imu_report(h, title, text, length + 1, &length);
    PyObject *result = st == GYRF_OK ? PyUnicode_DecodeUTF8(text, (Py_ssize_t)length, "replace") : gyrf_py_imu_fail(h, st);
    free(text);
    return result;
}
%}

/* gyrf.capi.lot_*: the lot of gyrf-lot.h for gyrf.batch (limits, verdicts,
 * lot statistics). A capsule owns the handle. lot_add_row's terms: value,
 * low, high, resolved of noise_density, bias_instability, random_walk (12
 * numbers). */
%apply (double *IN_ARRAY1, size_t DIM1) { (const double *terms, size_t n_terms) };
%apply (double *IN_ARRAY1, size_t DIM1) { (const double *tau, size_t n_tau) };
%apply (double *IN_ARRAY1, size_t DIM1) { (const double *dev, size_t n_dev) };
%nothread lot_new;
%nothread lot_read_limits;
%nothread lot_add_row;
%nothread lot_judge;
%nothread lot_map_axis;
%nothread lot_add_curve;
%nothread lot_report;
%nothread lot_row;
%inline %{
static void gyrf_py_lot_free(PyObject *capsule)
{
    gyrf_lot_destroy((gyrf_lot *)PyCapsule_GetPointer(capsule, "gyrf_lot"));
}

static PyObject *lot_new(void)
{
    gyrf_lot *h = NULL;
    if (gyrf_lot_create(&h) != GYRF_OK)
        return PyErr_NoMemory();
    PyObject *capsule = PyCapsule_New(h, "gyrf_lot", gyrf_py_lot_free);
    if (!capsule)
        gyrf_lot_destroy(h);
    return capsule;
}

static PyObject *lot_read_limits(PyObject *capsule, const char *path, const char *text)
{
    gyrf_lot *h = (gyrf_lot *)PyCapsule_GetPointer(capsule, "gyrf_lot");
    if (!h)
        return NULL;
    gyrf_status st = text ? gyrf_lot_read_limits_text(h, text, path) : gyrf_lot_read_limits(h, path);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_lot_last_error(h));
        return NULL;
    }
    Py_RETURN_NONE;
}

/* unit and reason: str (a file name's bytes kept: surrogateescape, as
 * os.fsdecode gives them) or bytes. */
static PyObject *lot_add_row(PyObject *capsule, PyObject *unit_text, const char *axis, int sensor, int ok,
                             PyObject *reason_text, double hours, const double *terms, size_t n_terms)
{
    gyrf_lot *h = (gyrf_lot *)PyCapsule_GetPointer(capsule, "gyrf_lot");
    if (!h)
        return NULL;
    if (n_terms != 12) {
        PyErr_SetString(PyExc_ValueError, "lot_add_row: 12 term numbers");
        return NULL;
    }
    PyObject *unit_bytes = PyUnicode_Check(unit_text) ? PyUnicode_AsEncodedString(unit_text, "utf-8", "surrogateescape")
                                                      : PyBytes_FromObject(unit_text);
    PyObject *reason_bytes = !unit_bytes ? NULL
                             : PyUnicode_Check(reason_text) ? PyUnicode_AsEncodedString(reason_text, "utf-8", "surrogateescape")
                                                            : PyBytes_FromObject(reason_text);
    if (!unit_bytes || !reason_bytes) {
        Py_XDECREF(unit_bytes);
        return NULL;
    }
    const char *unit = PyBytes_AS_STRING(unit_bytes), *reason = PyBytes_AS_STRING(reason_bytes);
    gyrf_lot_row r;
    memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    r.unit = unit;
    r.axis = axis;
    r.sensor = (gyrf_imu_sensor)sensor;
    r.ok = ok;
    r.reason = reason;
    r.hours = hours;
    gyrf_lot_term *t[3] = {&r.noise_density, &r.bias_instability, &r.random_walk};
    for (int i = 0; i < 3; ++i) {
        t[i]->value = terms[4 * i];
        t[i]->low = terms[4 * i + 1];
        t[i]->high = terms[4 * i + 2];
        t[i]->resolved = terms[4 * i + 3] != 0.0;
    }
    gyrf_status st = gyrf_lot_add_row(h, &r);
    Py_DECREF(unit_bytes);
    Py_DECREF(reason_bytes);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_lot_last_error(h));
        return NULL;
    }
    Py_RETURN_NONE;
}

static PyObject *gyrf_py_lot_text(gyrf_lot *h, size_t index, gyrf_lot_text_key key)
{
    size_t length = 0;
    gyrf_status st = gyrf_lot_text(h, index, key, NULL, 0, &length);
    char *text = st == GYRF_OK ? (char *)malloc(length + 1) : NULL;
    if (st == GYRF_OK && !text)
        return PyErr_NoMemory();
    if (st == GYRF_OK)
        st = gyrf_lot_text(h, index, key, text, length + 1, &length);
    PyObject *result = NULL;
    if (st == GYRF_OK)
        result = PyUnicode_DecodeUTF8(text, (Py_ssize_t)length, "surrogateescape");
    else
        gyrf_py_raise(st, gyrf_lot_last_error(h));
    free(text);
    return result;
}

/* A channel name's sensor axis in the lot statistics ("x", "y", "z", or ""
 * for a group of its own). */
static PyObject *lot_map_axis(PyObject *capsule, const char *name, const char *axis)
{
    gyrf_lot *h = (gyrf_lot *)PyCapsule_GetPointer(capsule, "gyrf_lot");
    if (!h)
        return NULL;
    gyrf_status st = gyrf_lot_map_axis(h, name, axis);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_lot_last_error(h));
        return NULL;
    }
    Py_RETURN_NONE;
}

/* A unit's curve for the report: taus and deviations (SI; NaN where none). */
static PyObject *lot_add_curve(PyObject *capsule, PyObject *unit_text, const char *axis, int sensor, const double *tau,
                               size_t n_tau, const double *dev, size_t n_dev)
{
    gyrf_lot *h = (gyrf_lot *)PyCapsule_GetPointer(capsule, "gyrf_lot");
    if (!h)
        return NULL;
    if (n_tau != n_dev) {
        PyErr_SetString(PyExc_ValueError, "lot_add_curve: tau and dev of different lengths");
        return NULL;
    }
    PyObject *unit_bytes = PyUnicode_Check(unit_text) ? PyUnicode_AsEncodedString(unit_text, "utf-8", "surrogateescape")
                                                      : PyBytes_FromObject(unit_text);
    if (!unit_bytes)
        return NULL;
    gyrf_status st = gyrf_lot_add_curve(h, PyBytes_AS_STRING(unit_bytes), axis, (gyrf_imu_sensor)sensor, tau, dev, n_tau);
    Py_DECREF(unit_bytes);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_lot_last_error(h));
        return NULL;
    }
    Py_RETURN_NONE;
}

/* The report page (gyrf_lot_report) as str; title None: the library's. */
static PyObject *lot_report(PyObject *capsule, const char *title)
{
    gyrf_lot *h = (gyrf_lot *)PyCapsule_GetPointer(capsule, "gyrf_lot");
    if (!h)
        return NULL;
    size_t length = 0;
    gyrf_status st = gyrf_lot_report(h, title, NULL, 0, &length);
    char *text = st == GYRF_OK ? (char *)malloc(length + 1) : NULL;
    if (st == GYRF_OK && !text)
        return PyErr_NoMemory();
    if (st == GYRF_OK)
        st = gyrf_lot_report(h, title, text, length + 1, &length);
    PyObject *result = NULL;
    if (st == GYRF_OK)
        result = PyUnicode_DecodeUTF8(text, (Py_ssize_t)length, "surrogateescape");
    else
        gyrf_py_raise(st, gyrf_lot_last_error(h));
    free(text);
    return result;
}

/* Judge the rows; the summary as JSON text. */
static PyObject *lot_judge(PyObject *capsule, double k)
{
    gyrf_lot *h = (gyrf_lot *)PyCapsule_GetPointer(capsule, "gyrf_lot");
    if (!h)
        return NULL;
    gyrf_status st = gyrf_lot_judge(h, k);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_lot_last_error(h));
        return NULL;
    }
    return gyrf_py_lot_text(h, 0, GYRF_LOT_SUMMARY_JSON);
}

/* Row i's (verdict name, verdict reason, outlier, outlier terms). */
static PyObject *lot_row(PyObject *capsule, size_t index)
{
    gyrf_lot *h = (gyrf_lot *)PyCapsule_GetPointer(capsule, "gyrf_lot");
    if (!h)
        return NULL;
    gyrf_lot_verdict v = GYRF_LOT_NO_LIMITS;
    int outlier = 0;
    gyrf_status st = gyrf_lot_get_verdict(h, index, &v, &outlier);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_lot_last_error(h));
        return NULL;
    }
    PyObject *reason = gyrf_py_lot_text(h, index, GYRF_LOT_VERDICT_REASON);
    PyObject *terms = reason ? gyrf_py_lot_text(h, index, GYRF_LOT_OUTLIER_TERMS) : NULL;
    if (!terms) {
        Py_XDECREF(reason);
        return NULL;
    }
    return Py_BuildValue("(sNON)", gyrf_lot_verdict_name(v), reason, outlier ? Py_True : Py_False, terms);
}
%}

/* gyrf.capi.monitor_*: the health monitor (gyrf-monitor.h) for
 * gyrf.Monitor. A capsule owns the handle. monitor_new(json_text, sensor,
 * settings) with settings (rate_hz, false_alarms_per_hour, window_s,
 * horizon_s, random_walk_horizon_s, motion_factor, tolerance), 0 = the
 * default; monitor_push(capsule, t_s[n], x[n * axes]) pushes every sample
 * and returns the windows it completed, each (end_s, [report per axis]),
 * and the events it raised, each (t_s, axis, kind, term, verdict, value); a
 * report is (verdicts[3], estimates[3], lows[3], highs[3], factors[3],
 * factor lows[3], factor highs[3], decidable_in_s[3], taus[3], faults). */
%apply (double *IN_ARRAY1, size_t DIM1) { (const double *settings, size_t n_settings) };
%apply (double *IN_ARRAY1, size_t DIM1) { (const double *t_s, size_t n_t) };
%apply (double *IN_ARRAY1, size_t DIM1) { (const double *x, size_t n_x) };
%nothread monitor_new;
%nothread monitor_push;
%nothread monitor_axes;
%inline %{
static void gyrf_py_monitor_free(PyObject *capsule)
{
    gyrf_monitor_destroy((gyrf_monitor *)PyCapsule_GetPointer(capsule, "gyrf_monitor"));
}

static PyObject *monitor_new(const char *json_text, const char *sensor, const double *settings, size_t n_settings)
{
    gyrf_monitor_config c;
    memset(&c, 0, sizeof c);
    c.struct_size = sizeof c;
    double *f[7] = {&c.rate_hz, &c.false_alarms_per_hour, &c.window_s, &c.horizon_s, &c.random_walk_horizon_s,
                    &c.motion_factor, &c.tolerance};
    for (size_t i = 0; i < n_settings && i < 7; ++i)
        *f[i] = settings[i];
    gyrf_monitor *h = NULL;
    gyrf_status st = gyrf_monitor_create_json(&h, &c, json_text, sensor);
    if (st != GYRF_OK) {
        gyrf_py_raise(st, gyrf_monitor_open_error());
        return NULL;
    }
    PyObject *capsule = PyCapsule_New(h, "gyrf_monitor", gyrf_py_monitor_free);
    if (!capsule)
        gyrf_monitor_destroy(h);
    return capsule;
}

static PyObject *monitor_axes(PyObject *capsule)
{
    gyrf_monitor *h = (gyrf_monitor *)PyCapsule_GetPointer(capsule, "gyrf_monitor");
    if (!h)
        return NULL;
    size_t n = 0;
    gyrf_monitor_axes(h, &n);
    PyObject *names = PyList_New((Py_ssize_t)n);
    for (size_t a = 0; a < n; ++a)
        PyList_SET_ITEM(names, (Py_ssize_t)a, PyUnicode_FromString(gyrf_monitor_axis_name(h, a)));
    return names;
}

static PyObject *gyrf_py_triple(const double *v)
{
    return Py_BuildValue("(ddd)", v[0], v[1], v[2]);
}

static PyObject *gyrf_py_monitor_reports(gyrf_monitor *h)
{
    size_t n = 0;
    gyrf_monitor_axes(h, &n);
    PyObject *out = PyList_New((Py_ssize_t)n);
    for (size_t a = 0; a < n; ++a) {
        gyrf_monitor_axis_report r;
        memset(&r, 0, sizeof r);
        r.struct_size = sizeof r;
        gyrf_monitor_report(h, a, &r);
        PyList_SET_ITEM(out, (Py_ssize_t)a,
                        Py_BuildValue("((iii)NNNNNNNNI)", r.verdict[0], r.verdict[1], r.verdict[2], gyrf_py_triple(r.estimate),
                                      gyrf_py_triple(r.low), gyrf_py_triple(r.high), gyrf_py_triple(r.factor),
                                      gyrf_py_triple(r.factor_low), gyrf_py_triple(r.factor_high),
                                      gyrf_py_triple(r.decidable_in_s), gyrf_py_triple(r.tau_s), r.faults));
    }
    return out;
}

static PyObject *monitor_push(PyObject *capsule, const double *t_s, size_t n_t, const double *x, size_t n_x)
{
    gyrf_monitor *h = (gyrf_monitor *)PyCapsule_GetPointer(capsule, "gyrf_monitor");
    if (!h)
        return NULL;
    size_t axes = 0;
    gyrf_monitor_axes(h, &axes);
    if (n_x != n_t * axes) {
        gyrf_py_raise(GYRF_E_INVALID_ARG, "values must hold one row of every axis per time stamp");
        return NULL;
    }
    PyObject *windows = PyList_New(0), *events = PyList_New(0);
    uint64_t seen = 0;
    gyrf_monitor_windows(h, &seen, NULL);
    gyrf_monitor_event ev[64];
    for (size_t i = 0; i < n_t; ++i) {
        gyrf_monitor_push(h, (int64_t)llround(t_s[i] * 1e9), x + i * axes);
        uint64_t w = 0;
        double end_s = 0.0;
        gyrf_monitor_windows(h, &w, &end_s);
        size_t count = 0;
        do {
            gyrf_monitor_take_events(h, ev, 64, &count, NULL);
            for (size_t k = 0; k < count; ++k) {
                PyObject *e = Py_BuildValue("(diiiid)", ev[k].t_s, ev[k].axis, ev[k].kind, ev[k].term, ev[k].verdict,
                                            ev[k].value);
                PyList_Append(events, e);
                Py_DECREF(e);
            }
        } while (count == 64);
        if (w != seen) {
            seen = w;
            PyObject *row = Py_BuildValue("(dN)", end_s, gyrf_py_monitor_reports(h));
            PyList_Append(windows, row);
            Py_DECREF(row);
        }
    }
    int worst = 0;
    gyrf_monitor_worst(h, &worst, NULL);
    return Py_BuildValue("(NNi)", windows, events, worst);
}
%}
