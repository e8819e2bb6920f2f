// Owning wrappers of the library's handles for the tool (RAII over the C
// API): created in the constructor (out of memory is a CommandError), freed in
// the destructor, not copyable; a rejected setting is a CommandError with the
// handle's message. array() is the two-call idiom of gyrf-common.h.
#pragma once

#include "common.hpp"

#include <gyrf/gyrf.h>

#include <cmath>
#include <string>
#include <vector>

namespace gyrf_tool {

// A per-tau or per-coefficient result array of a handle.
inline std::vector<double> array(const gyrf_allan *h, gyrf_allan_array key)
{
    size_t count = 0;
    gyrf_allan_get_array(h, key, nullptr, 0, &count);
    std::vector<double> v(count);
    gyrf_allan_get_array(h, key, v.data(), v.size(), &count);
    v.resize(count);
    return v;
}

inline std::vector<double> array(const gyrf_ar *h, gyrf_ar_array key)
{
    size_t count = 0;
    gyrf_ar_get_array(h, key, nullptr, 0, &count);
    std::vector<double> v(count);
    gyrf_ar_get_array(h, key, v.data(), v.size(), &count);
    v.resize(count);
    return v;
}

struct AllanHandle {
    gyrf_allan *h = nullptr;
    AllanHandle()
    {
        if (gyrf_allan_create(&h) != GYRF_OK)
            throw CommandError{1, "out of memory"};
    }
    ~AllanHandle() { gyrf_allan_destroy(h); }
    AllanHandle(const AllanHandle &) = delete;
    AllanHandle &operator=(const AllanHandle &) = delete;
    void set(gyrf_allan_param k, double v)
    {
        if (gyrf_allan_set_param(h, k, v) != GYRF_OK)
            throw CommandError{2, gyrf_allan_last_error(h)};
    }
    std::vector<double> array(gyrf_allan_array key) const { return gyrf_tool::array(h, key); }
    // One fit figure (NaN where there is none).
    double fit(gyrf_allan_fit_key key) const
    {
        double v = NAN;
        gyrf_allan_fit_get(h, key, &v);
        return v;
    }
};

struct ArHandle {
    gyrf_ar *h = nullptr;
    ArHandle()
    {
        if (gyrf_ar_create(&h) != GYRF_OK)
            throw CommandError{1, "out of memory"};
    }
    ~ArHandle() { gyrf_ar_destroy(h); }
    ArHandle(const ArHandle &) = delete;
    ArHandle &operator=(const ArHandle &) = delete;
    void set(gyrf_ar_param key, double value)
    {
        if (gyrf_ar_set_param(h, key, value) != GYRF_OK)
            throw CommandError{2, gyrf_ar_last_error(h)};
    }
    double get(gyrf_ar_value key) const
    {
        double v = NAN;
        gyrf_ar_get(h, key, &v);
        return v;
    }
    std::vector<double> array(gyrf_ar_array key) const { return gyrf_tool::array(h, key); }
};

// A live source (iio:, serial:) opened from its URI; a failure to open is a
// CommandError naming the URI (exit 2 for a bad URI or a missing device).
struct SourceHandle {
    gyrf_source *h = nullptr;
    explicit SourceHandle(const std::string &uri)
    {
        const gyrf_status st = gyrf_source_open(&h, uri.c_str());
        if (st != GYRF_OK)
            throw CommandError{exit_status_of(st) == 2 || st == GYRF_E_IO ? 2 : 1, uri + ": " + gyrf_source_open_error()};
    }
    ~SourceHandle() { gyrf_source_close(h); }
    SourceHandle(const SourceHandle &) = delete;
    SourceHandle &operator=(const SourceHandle &) = delete;
};

} // namespace gyrf_tool
