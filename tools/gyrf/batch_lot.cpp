// Limits, verdicts and lot statistics of gyrf batch (batch_lot.hpp).
#include "batch_lot.hpp"

#include "common.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace gyrf_tool {

namespace {

std::string sci_text(double v) { return fmt(v, "%.4g"); }

double median(std::vector<double> v)
{
    if (v.empty())
        return NAN;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double number_or_nan(const nlohmann::json &j)
{
    return j.is_number() ? j.get<double>() : NAN;
}

// A row's value of a term, the ends of its 68 % interval and whether the
// record resolves it (an unresolved random walk: its upper bound is `high`).
struct TermValue {
    double value = NAN, low = NAN, high = NAN;
    bool resolved = false;
};

TermValue term_value(const nlohmann::json &row, const std::string &term)
{
    TermValue t;
    t.value = number_or_nan(row[term]);
    t.resolved = row.value(term + "_resolved", false);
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

// A mapping's key as text; a key that is not a scalar ({a: 1}: 2, [x]: 3)
// is refused naming the file and its line.
std::string yaml_key(const YAML::Node &k, const std::string &file)
{
    if (!k.IsScalar())
        throw CommandError{2, file + ":" + std::to_string(k.Mark().line + 1) + ": a key that is not a name"};
    return k.Scalar();
}

double yaml_number(const YAML::Node &n, const std::string &file, const std::string &key)
{
    double v = NAN;
    try {
        v = n.as<double>();
    } catch (const YAML::Exception &) {
        throw CommandError{2, file + ": " + key + ": not a number"};
    }
    if (!std::isfinite(v) || v < 0.0)
        throw CommandError{2, file + ": " + key + ": must be a finite number >= 0"};
    return v;
}

} // namespace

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

Limits read_limits(const std::string &path)
{
    Limits l;
    if (path.empty())
        return l;
    l.file = path;
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile &) {
        throw CommandError{2, path + ": cannot read the limits file"};
    } catch (const YAML::Exception &e) {
        throw CommandError{2, path + ":" + std::to_string(e.mark.line + 1) + ": not YAML: " + e.msg};
    }
    if (!root.IsMap())
        throw CommandError{2, path + ": the limits file must be a mapping (gyroscope:, accelerometer:, min_hours:, k_sigma:)"};
    for (const auto &entry : root) {
        const std::string key = yaml_key(entry.first, path);
        if (key == "min_hours") {
            l.min_hours = yaml_number(entry.second, path, key);
        } else if (key == "k_sigma") {
            l.k_sigma = yaml_number(entry.second, path, key);
            if (!(l.k_sigma > 0.0))
                throw CommandError{2, path + ": k_sigma: must be > 0"};
        } else if (key == "gyroscope" || key == "accelerometer") {
            if (!entry.second.IsMap())
                throw CommandError{2, path + ": " + key + ": a mapping of noise_density, bias_instability, random_walk"};
            for (const auto &t : entry.second) {
                const std::string term = yaml_key(t.first, path);
                if (std::find(std::begin(kLotTerms), std::end(kLotTerms), term) == std::end(kLotTerms))
                    throw CommandError{2, path + ": " + key + "." + term +
                                              ": unknown term (noise_density, bias_instability, random_walk)"};
                TermLimit tl;
                if (t.second.IsScalar()) {
                    tl.max = yaml_number(t.second, path, key + "." + term);
                } else if (t.second.IsMap()) {
                    for (const auto &b : t.second) {
                        const std::string bound = yaml_key(b.first, path);
                        const std::string where = key + "." + term + "." + bound;
                        if (bound == "max")
                            tl.max = yaml_number(b.second, path, where);
                        else if (bound == "min")
                            tl.min = yaml_number(b.second, path, where);
                        else
                            throw CommandError{2, path + ": " + where + ": unknown bound (min, max)"};
                    }
                } else {
                    throw CommandError{2, path + ": " + key + "." + term + ": a number (the maximum) or {min:, max:}"};
                }
                if (std::isfinite(tl.min) && std::isfinite(tl.max) && tl.min > tl.max)
                    throw CommandError{2, path + ": " + key + "." + term + ": min > max"};
                l.terms[key][term] = tl;
            }
        } else {
            throw CommandError{2, path + ": unknown key " + key +
                                      " (gyroscope, accelerometer, min_hours, k_sigma)"};
        }
    }
    return l;
}

void apply_limits(std::vector<nlohmann::json> &rows, const Limits &limits)
{
    for (nlohmann::json &row : rows) {
        if (row["status"] != "ok") {
            row["verdict"] = "error";
            row["verdict_reason"] = row["reason"];
            continue;
        }
        if (limits.file.empty()) {
            row["verdict"] = "no limits";
            row["verdict_reason"] = "";
            continue;
        }
        // fail: the estimate is beyond the limit; marginal: the estimate
        // is within it but its 68 % interval (for an unresolved random
        // walk, its upper bound) reaches past it.
        int worst = 0; // 0 pass, 1 marginal, 2 fail
        std::string reason;
        auto note = [&](int level, const std::string &text) {
            worst = std::max(worst, level);
            reason += (reason.empty() ? "" : "; ") + text;
        };
        const double hours = number_or_nan(row["hours"]);
        if (std::isfinite(limits.min_hours) && !(hours >= limits.min_hours))
            note(2, "record " + fmt(hours, "%.3g") + " h < min_hours " + fmt(limits.min_hours, "%g"));
        const auto sensor = limits.terms.find(row["sensor"].get<std::string>());
        if (sensor != limits.terms.end())
            for (const auto &[term, tl] : sensor->second) {
                const TermValue v = term_value(row, term);
                if (!std::isfinite(v.value)) {
                    note(2, term + " not measured");
                    continue;
                }
                if (std::isfinite(tl.max)) {
                    if (v.value > tl.max)
                        note(2, term + " " + sci_text(v.value) + " > max " + sci_text(tl.max));
                    else if (!(v.high <= tl.max))
                        note(1, term + (v.resolved || term == "bias_instability" ? " interval" : " upper bound") + " " +
                                    sci_text(v.high) + " > max " + sci_text(tl.max));
                }
                if (std::isfinite(tl.min)) {
                    if (v.value < tl.min)
                        note(2, term + " " + sci_text(v.value) + " < min " + sci_text(tl.min));
                    else if (!(v.low >= tl.min))
                        note(1, term + " interval " + sci_text(v.low) + " < min " + sci_text(tl.min));
                }
            }
        row["verdict"] = worst == 2 ? "fail" : worst == 1 ? "marginal" : "pass";
        row["verdict_reason"] = reason;
    }
}

nlohmann::json analyse_lot(std::vector<nlohmann::json> &rows, double k)
{
    using nlohmann::json;
    struct Member {
        std::size_t row;
        double log_value, log_sigma; // log10 of the value, and of its own 68 % half-interval
    };
    // (sensor, axis, term) -> members, in the rows' order.
    std::map<std::tuple<std::string, std::string, std::string>, std::vector<Member>> groups;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        json &row = rows[i];
        row["outlier"] = false;
        row["outlier_terms"] = "";
        if (row["status"] != "ok")
            continue;
        for (const char *term : kLotTerms) {
            const TermValue v = term_value(row, term);
            if (v.resolved && v.value > 0.0 && std::isfinite(v.value)) {
                const double half = 0.5 * (v.high - v.low) / v.value / std::log(10.0);
                groups[{row["sensor"].get<std::string>(), row["axis"].get<std::string>(), term}].push_back(
                    {i, std::log10(v.value), std::isfinite(half) ? half : 0.0});
            }
        }
    }
    json summary;
    summary["k_sigma"] = k;
    summary["groups"] = json::array();
    summary["outliers"] = json::array();
    for (auto &[key, members] : groups) {
        const auto &[sensor, axis, term] = key;
        std::vector<double> logs;
        for (const Member &m : members)
            logs.push_back(m.log_value);
        const double med = median(logs);
        std::vector<double> dev;
        for (double v : logs)
            dev.push_back(std::abs(v - med));
        const double spread = 1.4826 * median(dev); // the normal's sigma from the MAD
        const bool tested = members.size() >= 8 && spread > 0.0;
        std::vector<double> sorted = logs;
        std::sort(sorted.begin(), sorted.end());
        json g = {{"sensor", sensor},
                  {"axis", axis},
                  {"term", term},
                  {"count", members.size()},
                  {"median", std::pow(10.0, med)},
                  {"spread_log10", spread},
                  {"spread_factor", std::pow(10.0, spread)},
                  {"min", std::pow(10.0, sorted.front())},
                  {"max", std::pow(10.0, sorted.back())},
                  {"outlier_test", tested},
                  {"low_limit", tested ? json(std::pow(10.0, med - k * spread)) : json(nullptr)},
                  {"high_limit", tested ? json(std::pow(10.0, med + k * spread)) : json(nullptr)}};
        summary["groups"].push_back(g);
        if (!tested)
            continue;
        for (const Member &m : members) {
            // A unit whose own interval is wider than the lot's spread (a poor
            // fit of that axis) is measured against its own uncertainty.
            const double z = (m.log_value - med) / std::max(spread, m.log_sigma);
            if (std::abs(z) <= k)
                continue;
            json &row = rows[m.row];
            row["outlier"] = true;
            std::string terms = row["outlier_terms"];
            row["outlier_terms"] = terms + (terms.empty() ? "" : " ") + term + "(z=" + fmt(z, "%.1f") + ")";
            summary["outliers"].push_back({{"unit", row["unit"]},
                                           {"axis", axis},
                                           {"sensor", sensor},
                                           {"term", term},
                                           {"value", std::pow(10.0, m.log_value)},
                                           {"z", z}});
        }
    }
    return summary;
}

} // namespace gyrf_tool
