// The lot of a batch characterisation through the library's gyrf_lot
// (gyrf-lot.h): the limits file, each row's verdict and outlier flags, the
// lot summary. The rows are JSON objects with the fields of docs/fleet.md,
// so the journal, the CSV and the JSON output all hold the same values.
#pragma once

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace gyrf_tool {

class Lot {
public:
    // limits: a limits file (docs/fleet.md), "" for none; a bad file is a
    // CommandError (status 2) with the library's message naming it.
    explicit Lot(const std::string &limits);
    ~Lot();
    Lot(const Lot &) = delete;
    Lot &operator=(const Lot &) = delete;

    // Sets each row's "verdict", "verdict_reason", "outlier" and
    // "outlier_terms"; returns the lot summary (k_sigma, groups, outliers).
    // k <= 0: the limits' k_sigma, else 4. Once per Lot: the rows are added
    // to its one handle. axis_map: NAME=AXIS entries (x, y, z, or none for a
    // group of its own name) before the library's naming rule; a bad entry is
    // a CommandError (status 2).
    nlohmann::json judge(std::vector<nlohmann::json> &rows, double k, const std::vector<std::string> &axis_map = {});

    // The report page (gyrf_lot_report), after judge(): the curves of the
    // entries (each with "unit" and "curves": axis, sensor, tau, dev) added
    // first. A library failure is a CommandError.
    std::string report(const std::vector<nlohmann::json> &entries, const std::string &title);

    // The maximum of a sensor's term ("gyroscope", "noise_density"), NaN for none.
    double limit_max(const char *sensor, const char *term) const;

private:
    gyrf_lot *h_ = nullptr;
};

// The CSV columns of a row, in order.
const std::vector<std::string> &row_columns();

} // namespace gyrf_tool
