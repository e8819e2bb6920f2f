// Status text and version queries.
#include "gyrf/gyrf-common.h"
#include "gyrf/gyrf-version.h"

#include "api/guard.hpp"
#include "util/splitmix_noise.hpp"

extern "C" GYRF_API const char *gyrf_strerror(gyrf_status status) noexcept
{
    switch (gyrf::api::raw_enum(status)) {
    case GYRF_OK: return "success";
    case GYRF_E_INVALID_ARG: return "invalid argument";
    case GYRF_E_NO_MEMORY: return "out of memory";
    case GYRF_E_NOT_ENOUGH_DATA: return "not enough data";
    case GYRF_E_BAD_DATA: return "bad input data";
    case GYRF_E_NUMERICAL: return "numerical failure";
    case GYRF_E_IO: return "input/output error";
    case GYRF_E_UNSUPPORTED: return "operation not supported";
    case GYRF_E_STATE: return "invalid state for this call";
    case GYRF_E_INTERNAL: return "internal error";
    }
    return "unknown status code";
}

extern "C" GYRF_API const char *gyrf_version_string(void) noexcept
{
    return GYRF_VERSION_STRING;
}

extern "C" GYRF_API uint32_t gyrf_version_number(void) noexcept
{
    return GYRF_VERSION_NUMBER;
}

extern "C" GYRF_API gyrf_status gyrf_normals(uint64_t *state, double *out, size_t n) noexcept
{
    if (state == nullptr || (out == nullptr && n > 0))
        return GYRF_E_INVALID_ARG;
    gyrf::core::SplitMixNoise noise(*state);
    for (size_t i = 0; i < n; ++i)
        out[i] = noise.gauss();
    *state = noise.state();
    return GYRF_OK;
}
