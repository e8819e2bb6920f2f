// A lot of characterised units judged together: each unit's axis rows, the
// limits they are held to (a YAML file: docs/fleet.md "Limits"), the
// verdicts, and the lot's statistics per (sensor, axis, term) with the units
// that stand out. What gyrf batch and gyrf.batch compute, through gyrf-lot.h.
#pragma once

#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace gyrf::core::lot {

// The three terms judged and compared across the lot, in this order.
inline constexpr const char *kTerms[] = {"noise_density", "bias_instability", "random_walk"};

// A term of a row: its value and 68 % interval; resolved false: the record
// does not resolve it and [low, high] is [0, its upper bound] (the bias
// instability: its own interval either way).
struct TermValue {
    double value = NAN, low = NAN, high = NAN;
    bool resolved = false;
};

enum class Verdict { pass = 0, marginal = 1, fail = 2, no_limits = 3, error = 4 }; // pinned to gyrf_lot_verdict

struct Row {
    std::string unit, axis;
    bool accelerometer = false;
    bool ok = true;     // false: the unit failed (reason says why); no terms
    std::string reason;
    double hours = NAN;
    TermValue terms[3]; // in kTerms' order
    // Results of judge():
    Verdict verdict = Verdict::no_limits;
    std::string verdict_reason;
    bool outlier = false;
    std::string outlier_terms; // "random_walk(z=5.2) ..."
};

// A unit's Allan curve on one axis, for the report's plots (SI, s).
struct Curve {
    std::string unit, axis;
    bool accelerometer = false;
    std::vector<double> tau, dev, lo, hi, model; // lo, hi, model may be empty
};

// Limits of one term: above max or below min fails (NaN: none).
struct TermLimit {
    double min = NAN, max = NAN;
};

struct Limits {
    std::map<std::string, std::map<std::string, TermLimit>> terms; // sensor -> term -> limit
    double min_hours = NAN;
    double k_sigma = 0.0; // 0: not given
    std::string file;     // "" when none
};

// Reads and checks a limits file. Throws Error (io: unreadable;
// invalid_argument: not YAML, or a key or value at fault, naming the file,
// the key and where it can, the line).
Limits read_limits(const std::string &path);
// The same from the file's text; `name` stands for the file in messages.
Limits read_limits_text(const std::string &text, const std::string &name);

// One group of the lot's statistics.
struct Group {
    std::string sensor, axis, term;
    std::vector<std::string> channels; // the rows' own axis names in the group, sorted
    std::size_t count = 0;
    double median = NAN, spread_log10 = NAN, min = NAN, max = NAN;
    bool outlier_test = false;
    double low_limit = NAN, high_limit = NAN;
};
struct Outlier {
    std::string unit, axis, sensor, term;
    double value = NAN, z = NAN;
};
struct Summary {
    double k = 4.0;
    std::vector<Group> groups;
    std::vector<Outlier> outliers;
};

// Sets each row's verdict against `limits` (pass, marginal, fail; no limits
// without a file; error for a failed unit, its reason the verdict's), then
// the lot statistics per (sensor, axis, term) over the ok rows, on log10 of
// the resolved values: median and robust spread (1.4826 x the median
// absolute deviation); a value more than k spreads from the median (k of its
// own 68 % half-interval where that is the wider) is an outlier. Groups of
// fewer than 8 values are reported without an outlier test. k <= 0: the
// limits' k_sigma, else 4.
//
// Rows are grouped by sensor axis: a row's axis name maps to "x", "y" or "z"
// through `axis_map` (the caller's word; "" there keeps the name apart), else
// through the naming rule of imu/sensor_axis.hpp, else it is its own group.
using AxisMap = std::map<std::string, std::string>;
Summary judge(std::vector<Row> &rows, const Limits &limits, double k, const AxisMap &axis_map = {});

// The group axis of a row's axis name, as judge() forms the groups.
std::string group_axis(const std::string &axis, bool accelerometer, const AxisMap &axis_map);

// The summary as the JSON object of docs/fleet.md ("k_sigma", "groups",
// "outliers"), without the final newline.
std::string summary_json(const Summary &s);

const char *verdict_name(Verdict v);
const char *sensor_name(bool accelerometer);

} // namespace gyrf::core::lot
