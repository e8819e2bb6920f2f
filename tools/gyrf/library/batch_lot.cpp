// The lot of gyrf batch over gyrf_lot (batch_lot.hpp): JSON rows to the
// library's rows and its verdicts back.
#include "batch_lot.hpp"

#include "common.hpp"

#include <cmath>

namespace gyrf_tool {

namespace {

double number_or_nan(const nlohmann::json &j)
{
    return j.is_number() ? j.get<double>() : NAN;
}

// A row's term as the lot judges it: the value and its 68 % interval, or, for
// an unresolved N or K, [0, its upper bound].
gyrf_lot_term term_of(const nlohmann::json &row, const std::string &term)
{
    gyrf_lot_term t{number_or_nan(row[term]), NAN, NAN, row[term + "_resolved"] == true ? 1 : 0};
    if (term == "bias_instability") {
        t.low = number_or_nan(row["bias_instability_low"]);
        t.high = number_or_nan(row["bias_instability_high"]);
    } else if (t.resolved) {
        const double s = number_or_nan(row[term + "_sigma"]);
        t.low = std::max(0.0, t.value - s);
        t.high = t.value + s;
    } else {
        t.low = 0.0;
        t.high = number_or_nan(row[term + "_upper"]);
    }
    return t;
}

std::string text_of(const gyrf_lot *h, std::size_t index, gyrf_lot_text_key key)
{
    size_t length = 0;
    gyrf_lot_text(h, index, key, nullptr, 0, &length);
    std::string text(length + 1, '\0');
    gyrf_lot_text(h, index, key, text.data(), text.size(), &length);
    text.resize(length);
    return text;
}

} // namespace

Lot::Lot(const std::string &limits)
{
    if (gyrf_lot_create(&h_) != GYRF_OK)
        throw CommandError{1, "out of memory"};
    if (!limits.empty() && gyrf_lot_read_limits(h_, limits.c_str()) != GYRF_OK) {
        const std::string message = gyrf_lot_last_error(h_);
        gyrf_lot_destroy(h_);
        throw CommandError{2, message};
    }
}

Lot::~Lot() { gyrf_lot_destroy(h_); }

nlohmann::json Lot::judge(std::vector<nlohmann::json> &rows, double k, const std::vector<std::string> &axis_map)
{
    // The rows into this handle (its limits read once, by the constructor):
    // judge() is called once per batch, so the handle holds these rows alone.
    gyrf_lot *lot = h_;
    for (const nlohmann::json &row : rows) {
        const std::string unit = row["unit"].get<std::string>();
        const std::string axis = row["axis"].is_string() ? row["axis"].get<std::string>() : "";
        const std::string reason = row["reason"].is_string() ? row["reason"].get<std::string>() : "";
        gyrf_lot_row r{};
        r.struct_size = sizeof r;
        r.unit = unit.c_str();
        r.axis = axis.c_str();
        r.sensor = row["sensor"] == "accelerometer" ? GYRF_IMU_ACCELEROMETER : GYRF_IMU_GYROSCOPE;
        r.ok = row["status"] == "ok";
        r.reason = reason.c_str();
        r.hours = number_or_nan(row["hours"]);
        r.noise_density = term_of(row, "noise_density");
        r.bias_instability = term_of(row, "bias_instability");
        r.random_walk = term_of(row, "random_walk");
        if (gyrf_lot_add_row(lot, &r) != GYRF_OK)
            throw CommandError{1, gyrf_lot_last_error(lot)};
    }
    for (const std::string &entry : axis_map) {
        const std::size_t eq = entry.rfind('=');
        if (eq == std::string::npos || eq == 0)
            throw CommandError{2, "--axis-map " + entry + ": give NAME=AXIS (AXIS x, y, z or none)"};
        std::string axis = entry.substr(eq + 1);
        if (axis == "none")
            axis.clear();
        else if (axis.empty())
            throw CommandError{2, "--axis-map " + entry + ": give NAME=AXIS (AXIS x, y, z or none)"};
        if (gyrf_lot_map_axis(lot, entry.substr(0, eq).c_str(), axis.c_str()) != GYRF_OK)
            throw CommandError{2, "--axis-map " + entry + ": " + gyrf_lot_last_error(lot)};
    }
    if (gyrf_lot_judge(lot, k) != GYRF_OK)
        throw CommandError{2, gyrf_lot_last_error(lot)};
    for (std::size_t i = 0; i < rows.size(); ++i) {
        gyrf_lot_verdict v = GYRF_LOT_NO_LIMITS;
        int outlier = 0;
        gyrf_lot_get_verdict(lot, i, &v, &outlier);
        rows[i]["verdict"] = gyrf_lot_verdict_name(v);
        rows[i]["verdict_reason"] = text_of(lot, i, GYRF_LOT_VERDICT_REASON);
        rows[i]["outlier"] = outlier != 0;
        rows[i]["outlier_terms"] = text_of(lot, i, GYRF_LOT_OUTLIER_TERMS);
    }
    return nlohmann::json::parse(text_of(lot, 0, GYRF_LOT_SUMMARY_JSON));
}

std::string Lot::report(const std::vector<nlohmann::json> &entries, const std::string &title)
{
    for (const nlohmann::json &e : entries)
        for (const nlohmann::json &c : e["curves"]) {
            const std::vector<double> tau = c["tau"].get<std::vector<double>>();
            std::vector<double> dev;
            for (const nlohmann::json &d : c["dev"])
                dev.push_back(number_or_nan(d));
            const std::string unit = e["unit"].get<std::string>(), axis = c["axis"].get<std::string>();
            if (gyrf_lot_add_curve(h_, unit.c_str(), axis.c_str(),
                                   c["sensor"] == "accelerometer" ? GYRF_IMU_ACCELEROMETER : GYRF_IMU_GYROSCOPE,
                                   tau.data(), dev.data(), std::min(tau.size(), dev.size())) != GYRF_OK)
                throw CommandError{1, "report: " + unit + " " + axis + ": " + gyrf_lot_last_error(h_)};
        }
    size_t length = 0;
    gyrf_status st = gyrf_lot_report(h_, title.c_str(), nullptr, 0, &length);
    std::string text(length + 1, '\0');
    if (st == GYRF_OK)
        st = gyrf_lot_report(h_, title.c_str(), text.data(), text.size(), &length);
    if (st != GYRF_OK)
        throw CommandError{1, std::string("report: ") + gyrf_lot_last_error(h_)};
    text.resize(length);
    return text;
}

double Lot::limit_max(const char *sensor, const char *term) const
{
    double min = NAN, max = NAN;
    gyrf_lot_limit(h_, std::string(sensor) == "accelerometer" ? GYRF_IMU_ACCELEROMETER : GYRF_IMU_GYROSCOPE, term, &min,
                   &max);
    return max;
}

const std::vector<std::string> &row_columns()
{
    static const std::vector<std::string> columns = {
        "unit", "file", "status", "reason", "axis", "sensor", "si_unit", "samples", "rate_hz", "hours", "gaps",
        "noise_density", "noise_density_sigma", "noise_density_resolved", "noise_density_upper",
        "bias_instability", "bias_instability_low", "bias_instability_high", "bias_instability_tau",
        "bias_instability_resolved", "b_coefficient", "b_coefficient_sigma", "b_coefficient_resolved", "random_walk", "random_walk_sigma", "random_walk_resolved", "random_walk_upper",
        "fit_median_rel_error", "fit_worst_ratio", "fit_chi2_per_dof", "fit_tau_min", "fit_tau_max",
        "record_long_enough", "hours_for_random_walk_20pct", "verdict", "verdict_reason", "outlier", "outlier_terms",
        "warnings"};
    return columns;
}

} // namespace gyrf_tool
