// The enumerated settings of an AR identification as descriptor tables, rows
// in the order of their pinned public values (gyrf_ar_method, gyrf_criterion,
// gyrf_detrend, gyrf_outlier_mode): the names the tool's options and
// Python's keywords take, and one line each for help text.
#pragma once

namespace gyrf::core {

struct ArFamilyRow {
    int value;
    const char *name;
    const char *description;
};

enum class ArFamily { method, criterion, detrend, outliers };

// Row of `value` in a family, nullptr outside it; the row named `name`, nullptr for none or NULL.
const ArFamilyRow *find_ar_row(ArFamily family, int value);
const ArFamilyRow *find_ar_row(ArFamily family, const char *name);

} // namespace gyrf::core
