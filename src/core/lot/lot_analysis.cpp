// Verdicts and lot statistics (lot.hpp).
#include "lot/lot.hpp"

#include "imu/sensor_axis.hpp"

#include "util/median.hpp"
#include "util/number_text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>
#include <tuple>

namespace gyrf::core::lot {

namespace {

std::string g(double v, int precision) { return std::isfinite(v) ? general(v, precision) : "-"; }

std::size_t term_index(const std::string &term)
{
    for (std::size_t i = 0; i < 3; ++i)
        if (term == kTerms[i])
            return i;
    return 0;
}

// fail: the estimate is beyond the limit; marginal: the estimate is within
// it but its 68 % interval (for an unresolved random walk, its upper bound)
// reaches past it.
void apply_limits(Row &row, const Limits &limits)
{
    if (!row.ok) {
        row.verdict = Verdict::error;
        row.verdict_reason = row.reason;
        return;
    }
    if (limits.file.empty()) {
        row.verdict = Verdict::no_limits;
        row.verdict_reason.clear();
        return;
    }
    int worst = 0; // 0 pass, 1 marginal, 2 fail
    std::string reason;
    auto note = [&](int level, const std::string &text) {
        worst = std::max(worst, level);
        reason += (reason.empty() ? "" : "; ") + text;
    };
    if (std::isfinite(limits.min_hours) && !(row.hours >= limits.min_hours))
        note(2, "record " + g(row.hours, 3) + " h < min_hours " + g(limits.min_hours, 6));
    const auto sensor = limits.terms.find(sensor_name(row.accelerometer));
    if (sensor != limits.terms.end())
        for (const auto &[term, tl] : sensor->second) {
            const TermValue &v = row.terms[term_index(term)];
            if (!std::isfinite(v.value)) {
                note(2, term + " not measured");
                continue;
            }
            if (std::isfinite(tl.max)) {
                if (v.value > tl.max)
                    note(2, term + " " + g(v.value, 4) + " > max " + g(tl.max, 4));
                else if (!(v.high <= tl.max))
                    note(1, term + (v.resolved || term == "bias_instability" ? " interval" : " upper bound") + " " +
                                g(v.high, 4) + " > max " + g(tl.max, 4));
            }
            if (std::isfinite(tl.min)) {
                if (v.value < tl.min)
                    note(2, term + " " + g(v.value, 4) + " < min " + g(tl.min, 4));
                else if (!(v.low >= tl.min))
                    note(1, term + " interval " + g(v.low, 4) + " < min " + g(tl.min, 4));
            }
        }
    row.verdict = worst == 2 ? Verdict::fail : worst == 1 ? Verdict::marginal : Verdict::pass;
    row.verdict_reason = reason;
}

} // namespace

const char *verdict_name(Verdict v)
{
    switch (v) {
    case Verdict::pass: return "pass";
    case Verdict::marginal: return "marginal";
    case Verdict::fail: return "fail";
    case Verdict::no_limits: return "no limits";
    case Verdict::error: return "error";
    }
    return nullptr;
}

const char *sensor_name(bool accelerometer) { return accelerometer ? "accelerometer" : "gyroscope"; }

std::string group_axis(const std::string &axis, bool accelerometer, const AxisMap &axis_map)
{
    if (const auto it = axis_map.find(axis); it != axis_map.end())
        return it->second.empty() ? axis : it->second;
    const int a = imu::sensor_axis_of_name(axis, accelerometer);
    return a < 0 ? axis : std::string(1, static_cast<char>('x' + a));
}

Summary judge(std::vector<Row> &rows, const Limits &limits, double k, const AxisMap &axis_map)
{
    Summary summary;
    summary.k = k > 0.0 ? k : limits.k_sigma > 0.0 ? limits.k_sigma : 4.0;
    struct Member {
        std::size_t row;
        double log_value, log_sigma; // log10 of the value, and of its own 68 % half-interval
    };
    // (sensor, axis, term) -> members, in the rows' order.
    std::map<std::tuple<std::string, std::string, std::string>, std::vector<Member>> groups;
    std::map<std::string, std::set<std::string>> channels; // group axis -> the rows' axis names
    for (std::size_t i = 0; i < rows.size(); ++i) {
        Row &row = rows[i];
        apply_limits(row, limits);
        row.outlier = false;
        row.outlier_terms.clear();
        if (!row.ok)
            continue;
        for (std::size_t t = 0; t < 3; ++t) {
            const TermValue &v = row.terms[t];
            if (v.resolved && v.value > 0.0 && std::isfinite(v.value)) {
                const double half = 0.5 * (v.high - v.low) / v.value / std::log(10.0);
                const std::string axis = group_axis(row.axis, row.accelerometer, axis_map);
                channels[std::string(sensor_name(row.accelerometer)) + "/" + axis].insert(row.axis);
                groups[{sensor_name(row.accelerometer), axis, kTerms[t]}].push_back(
                    {i, std::log10(v.value), std::isfinite(half) ? half : 0.0});
            }
        }
    }
    const double kk = summary.k;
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
        Group grp;
        grp.sensor = sensor;
        grp.axis = axis;
        grp.term = term;
        const std::set<std::string> &names = channels[sensor + "/" + axis];
        grp.channels.assign(names.begin(), names.end());
        grp.count = members.size();
        grp.median = std::pow(10.0, med);
        grp.spread_log10 = spread;
        grp.min = std::pow(10.0, *std::min_element(logs.begin(), logs.end()));
        grp.max = std::pow(10.0, *std::max_element(logs.begin(), logs.end()));
        grp.outlier_test = members.size() >= 8 && spread > 0.0;
        if (grp.outlier_test) {
            grp.low_limit = std::pow(10.0, med - kk * spread);
            grp.high_limit = std::pow(10.0, med + kk * spread);
        }
        summary.groups.push_back(grp);
        if (!grp.outlier_test)
            continue;
        for (const Member &m : members) {
            // A unit whose own interval is wider than the lot's spread (a poor
            // fit of that axis) is measured against its own uncertainty.
            const double z = (m.log_value - med) / std::max(spread, m.log_sigma);
            if (std::abs(z) <= kk)
                continue;
            Row &row = rows[m.row];
            row.outlier = true;
            row.outlier_terms += (row.outlier_terms.empty() ? "" : " ") + term + "(z=" +
                                 (std::isfinite(z) ? fixed(z, 1) : "-") + ")";
            summary.outliers.push_back({row.unit, row.axis, sensor, term, std::pow(10.0, m.log_value), z});
        }
    }
    return summary;
}

std::string summary_json(const Summary &s)
{
    using nlohmann::json;
    json j;
    j["k_sigma"] = s.k;
    j["groups"] = json::array();
    j["outliers"] = json::array();
    for (const Group &g : s.groups)
        j["groups"].push_back({{"sensor", g.sensor},
                               {"axis", g.axis},
                               {"channels", g.channels},
                               {"term", g.term},
                               {"count", g.count},
                               {"median", g.median},
                               {"spread_log10", g.spread_log10},
                               {"spread_factor", std::pow(10.0, g.spread_log10)},
                               {"min", g.min},
                               {"max", g.max},
                               {"outlier_test", g.outlier_test},
                               {"low_limit", g.outlier_test ? json(g.low_limit) : json(nullptr)},
                               {"high_limit", g.outlier_test ? json(g.high_limit) : json(nullptr)}});
    for (const Outlier &o : s.outliers)
        j["outliers"].push_back(
            {{"unit", o.unit}, {"axis", o.axis}, {"sensor", o.sensor}, {"term", o.term}, {"value", o.value}, {"z", o.z}});
    return j.dump(2, ' ', false, json::error_handler_t::replace);
}

} // namespace gyrf::core::lot
