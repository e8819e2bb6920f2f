/* gyrf-common.h: status codes, error text and version queries shared by every
 * part of libgyrf.
 *
 * Conventions used by all libgyrf headers:
 *  - Every function returning gyrf_status returns GYRF_OK (0) on success. On any
 *    error, output arguments and handle state are left unchanged unless the
 *    function's comment says otherwise.
 *  - Handles are opaque, distinct incomplete struct types. A handle is used by one
 *    thread at a time (not necessarily always the same thread); distinct handles
 *    may be used from different threads in parallel. The library has no mutable
 *    global state.
 *  - Arrays are contiguous C arrays; matrices are row-major. Counts are size_t.
 *  - Two-call idiom: functions that fill a caller buffer accept a NULL buffer (or
 *    a too small capacity) and then only report the needed count.
 *  - No C++ exception ever leaves the library.
 */
#ifndef GYRF_COMMON_H
#define GYRF_COMMON_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Every function is noexcept to a C++ caller: no exception leaves the library. */
#if defined(__cplusplus)
#define GYRF_NOEXCEPT noexcept
#else
#define GYRF_NOEXCEPT
#endif

#if defined(GYRF_BUILDING_LIBRARY) && defined(__GNUC__)
#define GYRF_API __attribute__((visibility("default")))
#else
#define GYRF_API
#endif

/* Status codes. The values are pinned: they are part of the ABI, are never
 * renumbered or reused, and new codes are only ever appended. */
typedef enum gyrf_status {
    GYRF_OK = 0,               /* success */
    GYRF_E_INVALID_ARG = 1,    /* an argument is NULL, out of range or malformed */
    GYRF_E_NO_MEMORY = 2,      /* memory allocation failed */
    GYRF_E_NOT_ENOUGH_DATA = 3,/* too few samples for the requested operation */
    GYRF_E_BAD_DATA = 4,       /* input data unusable (NaN/Inf, outliers rejected, constant series) */
    GYRF_E_NUMERICAL = 5,      /* numerical failure (singular system, no convergence) */
    GYRF_E_IO = 6,             /* input/output error from the operating system */
    GYRF_E_UNSUPPORTED = 7,    /* operation or option not supported by this build or object */
    GYRF_E_STATE = 8,          /* call not valid in the object's current state (e.g. no result yet) */
    GYRF_E_INTERNAL = 9        /* a bug in libgyrf: please report it */
} gyrf_status;

/* Static English text describing status. Never NULL, also for codes this
 * release does not know ("unknown status code"). The returned string must not
 * be freed. Thread-safe. Since 0.1. */
GYRF_API const char *gyrf_strerror(gyrf_status status) GYRF_NOEXCEPT;

/* Version of the library actually loaded, as "MAJOR.MINOR.PATCH". Static
 * string, never NULL, not to be freed. Thread-safe. Since 0.1. */
GYRF_API const char *gyrf_version_string(void) GYRF_NOEXCEPT;

/* Version of the library actually loaded, MAJOR * 10000 + MINOR * 100 + PATCH
 * (same encoding as GYRF_VERSION_NUMBER in gyrf-version.h). Thread-safe.
 * Since 0.1. */
GYRF_API uint32_t gyrf_version_number(void) GYRF_NOEXCEPT;

/* n normals N(0, 1) into out from the library's reproducible stream
 * (splitmix64 uniforms and Box-Muller, the stream of gyrf_imu's closed loop
 * and of the gyrf tool's simulations): *state is the seed at first and
 * advances, so that calls in a row continue one stream; the same seed gives
 * the same numbers on every platform and release. Errors:
 * GYRF_E_INVALID_ARG (NULL state, or out with n > 0). Thread-safe for
 * distinct states. Since 0.10. */
GYRF_API gyrf_status gyrf_normals(uint64_t *state, double *out, size_t n) GYRF_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* GYRF_COMMON_H */
