// The lot of a batch characterisation: each unit's rows (one per axis), the
// limits they are judged against, and the lot's statistics with its
// outliers. The rows are JSON objects with the fields of docs/fleet.md, so
// the journal, the CSV and the JSON output all hold the same values.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace gyrf_tool {

// The three terms judged and compared across the lot, as the rows name them.
inline constexpr const char *kLotTerms[] = {"noise_density", "bias_instability", "random_walk"};

// Limits of one term: a value above max or below min fails (NaN: none).
struct TermLimit {
    double min = NAN, max = NAN;
};

// A limits file (YAML): per sensor ("gyroscope", "accelerometer") and term,
// in the SI units of the rows; the shortest record that may pass; and the k
// of the outlier rule (0: the --k option's). Format: docs/fleet.md.
struct Limits {
    std::map<std::string, std::map<std::string, TermLimit>> terms;
    double min_hours = NAN;
    double k_sigma = 0.0;
    std::string file; // "" when no limits were given
};

// Reads and checks a limits file; throws CommandError (status 2) naming the
// file and the key at fault.
Limits read_limits(const std::string &path);

// Sets each ok row's "verdict" (pass, marginal, fail; "no limits" without
// a file) and "verdict_reason" from the limits.
void apply_limits(std::vector<nlohmann::json> &rows, const Limits &limits);

// The lot statistics per (sensor, axis, term) over the ok rows, on log10 of
// the resolved values: median and robust spread (1.4826 x the median
// absolute deviation); a value more than k spreads from the median (k of
// its own 68 % half-interval, where that is the wider) is an outlier. Sets each row's "outlier" and "outlier_terms"; returns the lot
// summary (groups, outliers, counts). Groups of fewer than 8 values are
// reported without an outlier test.
nlohmann::json analyse_lot(std::vector<nlohmann::json> &rows, double k);

// The CSV columns of a row, in order.
const std::vector<std::string> &row_columns();

} // namespace gyrf_tool
