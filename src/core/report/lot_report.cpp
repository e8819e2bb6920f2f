#include "report/lot_report.hpp"

#include "imu/sensor_axis.hpp"
#include "report/html_page.hpp"
#include "report/markup.hpp"
#include "report/svg_plot.hpp"
#include "util/number_text.hpp"

#include "gyrf/gyrf-version.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace gyrf::core::report {

namespace {

using lot::Curve;
using lot::Row;
using lot::Verdict;

// Worst first: the order the table opens in (after the outliers).
int severity(Verdict v)
{
    switch (v) {
    case Verdict::fail: return 0;
    case Verdict::error: return 1;
    case Verdict::marginal: return 2;
    case Verdict::pass: return 3;
    default: return 4;
    }
}

std::string verdict_cell(const Row &r)
{
    const std::string name = lot::verdict_name(r.verdict);
    std::string cls = name == "no limits" ? "verdict-none" : "verdict-" + name;
    return "<td class=\"" + cls + "\" data-sort=\"" + std::to_string(severity(r.verdict)) + "\">" + escape(name) +
           "</td>";
}

// A term of row i: its value, or "< bound" when unresolved (the JSON's
// <term>_upper); the bias instability's value either way.
std::string term_cell(const Row &r, std::size_t i, std::size_t t)
{
    const lot::TermValue &v = r.terms[t];
    const std::string term = lot::kTerms[t], base = "rows." + std::to_string(i) + ".";
    if (!r.ok)
        return "<td class=\"num\" data-value=\"null\">-</td>";
    if (t == 1 || v.resolved)
        return number_cell(v.value, base + term, v.resolved ? "" : "< ");
    return number_cell(v.high, base + term + "_upper", "< ");
}

// IEEE 952 asymptote of a limit: N / sqrt(tau), 0.664 B, K sqrt(tau / 3).
double asymptote(std::size_t t, double value, double tau)
{
    return t == 0 ? value / std::sqrt(tau) : t == 1 ? std::sqrt(2.0 * std::log(2.0) / M_PI) * value : value * std::sqrt(tau / 3.0);
}

std::string lot_plot_svg(const std::vector<const Curve *> &curves, const std::set<std::pair<std::string, std::string>> &outliers,
                         bool accelerometer, const lot::Limits &limits, const std::string &title)
{
    SvgPlot p;
    p.id = accelerometer ? "lot-accelerometer" : "lot-gyroscope";
    p.title = title;
    p.x_label = "averaging time \u03c4 (s)";
    p.y_label = std::string("Allan deviation (") + (accelerometer ? "m/s^2" : "rad/s") + ")";
    double tmin = INFINITY, tmax = 0.0;
    for (int pass = 0; pass < 2; ++pass) // the outliers drawn over the rest
        for (const Curve *c : curves) {
            const bool out = outliers.count({c->unit, c->axis}) > 0;
            if (out != (pass == 1))
                continue;
            for (double t : c->tau)
                if (t > 0.0) {
                    tmin = std::min(tmin, t);
                    tmax = std::max(tmax, t);
                }
            p.series.push_back({c->tau, c->dev, out ? "#c0281e" : "#a9c2ea", LineStyle::solid, out ? 1.6 : 0.6,
                                out ? c->unit + " " + c->axis : "", c->unit + " " + c->axis});
        }
    // The lot's median at each tau most curves share.
    std::map<double, std::vector<double>> at;
    for (const Curve *c : curves)
        for (std::size_t i = 0; i < c->tau.size() && i < c->dev.size(); ++i)
            if (std::isfinite(c->dev[i]) && c->dev[i] > 0.0)
                at[c->tau[i]].push_back(c->dev[i]);
    SvgSeries median{{}, {}, "#000", LineStyle::solid, 2.2, "", "lot median"};
    for (auto &[tau, v] : at) {
        if (v.size() * 2 < curves.size())
            continue;
        std::sort(v.begin(), v.end());
        median.x.push_back(tau);
        median.y.push_back(v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
    }
    p.series.push_back(median);
    p.legend.push_back({"units within the lot", "#a9c2ea"});
    p.legend.push_back({"outliers, named at their ends", "#c0281e"});
    p.legend.push_back({"lot median", "#000"});
    const char *sensor = lot::sensor_name(accelerometer);
    const auto limit_of = limits.terms.find(sensor);
    LineStyle style = LineStyle::dashed;
    for (std::size_t t = 0; t < 3 && limit_of != limits.terms.end() && tmax > tmin; ++t) {
        const auto it = limit_of->second.find(lot::kTerms[t]);
        if (it == limit_of->second.end() || !std::isfinite(it->second.max))
            continue;
        SvgSeries s{{}, {}, "#444", style, 1.2, "", std::string("limit: ") + lot::kTerms[t]};
        for (int k = 0; k <= 40; ++k) {
            const double tau = tmin * std::pow(tmax / tmin, k / 40.0);
            s.x.push_back(tau);
            s.y.push_back(asymptote(t, it->second.max, tau));
        }
        p.series.push_back(s);
        p.legend.push_back({std::string("limit: ") + lot::kTerms[t] + " " + shown(it->second.max), "#444", style});
        style = style == LineStyle::dashed ? LineStyle::dotted : LineStyle::dashed;
    }
    return render_svg(p);
}

std::string unit_plot_svg(const std::vector<const Curve *> &curves, bool accelerometer, const std::string &id,
                          const std::string &title, const lot::AxisMap &axis_map)
{
    SvgPlot p;
    p.id = id;
    p.title = title;
    p.width = 760;
    p.height = 340;
    p.x_label = "averaging time \u03c4 (s)";
    p.y_label = std::string("Allan deviation (") + (accelerometer ? "m/s^2" : "rad/s") + ")";
    for (std::size_t i = 0; i < curves.size(); ++i) {
        const Curve &c = *curves[i];
        const std::string g = lot::group_axis(c.axis, accelerometer, axis_map);
        const int a = g == "x" ? 0 : g == "y" ? 1 : g == "z" ? 2 : 3 + static_cast<int>(i);
        if (!c.lo.empty())
            p.bands.push_back({c.tau, c.lo, c.hi, axis_band_colour(a)});
        p.series.push_back({c.tau, c.dev, axis_colour(a), LineStyle::solid, 1.8, "", c.axis});
        if (!c.model.empty())
            p.series.push_back({c.tau, c.model, axis_colour(a), LineStyle::dashed, 1.3, "", c.axis + " fitted model"});
        p.legend.push_back({c.axis, axis_colour(a), LineStyle::solid, c.lo.empty() ? "" : axis_band_colour(a)});
    }
    return render_svg(p);
}

} // namespace

std::string lot_report_html(const std::vector<Row> &rows, const lot::Summary &summary, const lot::Limits &limits,
                            const std::vector<Curve> &curves, const lot::AxisMap &axis_map, const std::string &title)
{
    // Units in the order of their first row.
    std::vector<std::string> units;
    std::map<std::string, std::size_t> unit_index;
    for (const Row &r : rows)
        if (unit_index.emplace(r.unit, units.size()).second)
            units.push_back(r.unit);
    std::set<std::pair<std::string, std::string>> outlier_axes;
    std::set<std::string> outlier_units, failed_units;
    std::size_t counts[5] = {0, 0, 0, 0, 0};
    for (const Row &r : rows) {
        if (r.outlier) {
            outlier_axes.insert({r.unit, r.axis});
            outlier_units.insert(r.unit);
        }
        if (!r.ok)
            failed_units.insert(r.unit);
        else
            ++counts[static_cast<int>(r.verdict)];
    }
    std::string o = page_head(title.empty() ? "Lot report: " + std::to_string(units.size()) + " units" : title);
    o += "<table class=\"meta\"><tbody>\n";
    o += "<tr><td>units</td><td class=\"num\" id=\"unit-count\">" + std::to_string(units.size()) + "</td></tr>\n";
    o += "<tr><td>failed units</td><td class=\"num\" id=\"failed-count\">" + std::to_string(failed_units.size()) + "</td></tr>\n";
    o += "<tr><td>units with an outlier</td><td class=\"num\" id=\"outlier-count\">" + std::to_string(outlier_units.size()) +
         "</td></tr>\n";
    o += "<tr><td>limits</td>" + std::string("<td>") + escape(limits.file.empty() ? "none" : limits.file) + "</td></tr>\n";
    if (!limits.file.empty())
        o += "<tr><td>axis rows</td><td>" + std::to_string(counts[0]) + " pass, " + std::to_string(counts[1]) +
             " marginal, " + std::to_string(counts[2]) + " fail</td></tr>\n";
    o += "<tr><td>outlier rule</td><td>beyond " + general(summary.k, 6) +
         " robust spreads of the lot's median (log10 of each term, per sensor axis)</td></tr>\n</tbody></table>\n";

    // The lot plots.
    o += "<h2>Allan deviation of every unit</h2>\n";
    for (bool accelerometer : {false, true}) {
        std::vector<const Curve *> of;
        for (const Curve &c : curves)
            if (c.accelerometer == accelerometer)
                of.push_back(&c);
        if (of.empty())
            continue;
        std::size_t n_out = 0;
        for (const Curve *c : of)
            n_out += outlier_axes.count({c->unit, c->axis});
        o += "<figure>" +
             lot_plot_svg(of, outlier_axes, accelerometer, limits,
                          std::string(lot::sensor_name(accelerometer)) + ": " + std::to_string(of.size()) + " axes, " +
                              std::to_string(n_out) + " outliers") +
             "</figure>\n";
    }

    // The rows: outliers first, then by verdict, then as given.
    std::vector<std::size_t> order(rows.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const Row &x = rows[a], &y = rows[b];
        if (x.outlier != y.outlier)
            return x.outlier;
        return severity(x.verdict) < severity(y.verdict);
    });
    o += "<h2>Units</h2>\n<p>Click a column's header to sort by it, a unit's name to open its curves and terms. "
         "&lt; marks an upper bound (a term the record does not resolve). SI units: the gyroscope's N in "
         "rad/s/sqrt(Hz), bias instability in rad/s, K in rad/s^2/sqrt(Hz); the accelerometer's with m/s^2 in place of "
         "rad/s.</p>\n";
    o += "<table class=\"sortable\" id=\"units\"><thead><tr><th>unit</th><th>axis</th><th>sensor</th><th>verdict</th>"
         "<th>outlier</th><th>noise density N</th><th>bias instability</th><th>random walk K</th><th>hours</th>"
         "<th>why</th></tr></thead><tbody>\n";
    for (std::size_t i : order) {
        const Row &r = rows[i];
        const std::string base = "rows." + std::to_string(i) + ".";
        o += std::string("<tr data-row=\"") + std::to_string(i) + "\"" + (r.outlier ? " class=\"outlier\"" : "") + ">";
        o += "<td data-sort=\"" + escape(r.unit) + "\"><a class=\"open-unit\" href=\"#unit-" +
             std::to_string(unit_index[r.unit]) + "\">" + escape(r.unit) + "</a></td>";
        o += "<td>" + escape(r.axis) + "</td><td>" + (r.ok ? lot::sensor_name(r.accelerometer) : "") + "</td>";
        o += verdict_cell(r);
        o += "<td data-sort=\"" + std::string(r.outlier ? "0" : "1") + "\">" + escape(r.outlier ? r.outlier_terms : "") + "</td>";
        for (std::size_t t = 0; t < 3; ++t)
            o += term_cell(r, i, t);
        o += r.ok ? number_cell(r.hours, base + "hours", "", 4) : "<td class=\"num\" data-value=\"null\">-</td>";
        o += "<td>" + escape(r.ok ? r.verdict_reason : r.reason) + "</td></tr>\n";
    }
    o += "</tbody></table>\n";

    // The lot statistics.
    o += "<h2>Lot statistics</h2>\n<table class=\"sortable\" id=\"groups\"><thead><tr><th>sensor</th><th>axis</th>"
         "<th>channels</th><th>term</th><th>n</th><th>median</th><th>spread (x)</th><th>min</th><th>max</th>"
         "<th>outliers below</th><th>outliers above</th></tr></thead><tbody>\n";
    for (std::size_t g = 0; g < summary.groups.size(); ++g) {
        const lot::Group &grp = summary.groups[g];
        const std::string base = "lot.groups." + std::to_string(g) + ".";
        std::string channels;
        for (const std::string &c : grp.channels)
            channels += (channels.empty() ? "" : ", ") + c;
        o += "<tr><td>" + escape(grp.sensor) + "</td><td>" + escape(grp.axis) + "</td><td>" + escape(channels) +
             "</td><td>" + escape(grp.term) + "</td>";
        o += "<td class=\"num\" data-json=\"" + base + "count\" data-value=\"" + std::to_string(grp.count) + "\">" +
             std::to_string(grp.count) + "</td>";
        o += number_cell(grp.median, base + "median") + number_cell(std::pow(10.0, grp.spread_log10), base + "spread_factor") +
             number_cell(grp.min, base + "min") + number_cell(grp.max, base + "max");
        o += grp.outlier_test ? number_cell(grp.low_limit, base + "low_limit") + number_cell(grp.high_limit, base + "high_limit")
                              : std::string("<td colspan=\"2\">fewer than 8 values: no test</td>");
        o += "</tr>\n";
    }
    o += "</tbody></table>\n";

    // Each unit: its curves and its rows.
    o += "<h2>Each unit</h2>\n";
    for (std::size_t u = 0; u < units.size(); ++u) {
        const std::string &name = units[u];
        const Row *worst = nullptr;
        bool out = false;
        for (const Row &r : rows)
            if (r.unit == name) {
                if (!worst || severity(r.verdict) < severity(worst->verdict))
                    worst = &r;
                out = out || r.outlier;
            }
        o += "<details class=\"unit\" id=\"unit-" + std::to_string(u) + "\"><summary>" + escape(name) + " &mdash; " +
             lot::verdict_name(worst->verdict) + (out ? ", outlier" : "") + "</summary>\n";
        for (bool accelerometer : {false, true}) {
            std::vector<const Curve *> of;
            for (const Curve &c : curves)
                if (c.unit == name && c.accelerometer == accelerometer)
                    of.push_back(&c);
            if (!of.empty())
                o += "<figure>" +
                     unit_plot_svg(of, accelerometer, "unit-" + std::to_string(u) + (accelerometer ? "-a" : "-g"),
                                   name + ": " + lot::sensor_name(accelerometer), axis_map) +
                     "</figure>\n";
        }
        o += "<table><thead><tr><th>axis</th><th>sensor</th><th>verdict</th><th>noise density N</th><th>bias "
             "instability</th><th>random walk K</th><th>outlier terms</th><th>why</th></tr></thead><tbody>\n";
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const Row &r = rows[i];
            if (r.unit != name)
                continue;
            o += "<tr><td>" + escape(r.axis) + "</td><td>" + (r.ok ? lot::sensor_name(r.accelerometer) : "") + "</td>" +
                 verdict_cell(r) + term_cell(r, i, 0) + term_cell(r, i, 1) + term_cell(r, i, 2) + "<td>" +
                 escape(r.outlier_terms) + "</td><td>" + escape(r.ok ? r.verdict_reason : r.reason) + "</td></tr>\n";
        }
        o += "</tbody></table></details>\n";
    }
    o += "<footer>Written by libgyrf " GYRF_VERSION_STRING ". The rules: docs/fleet.md.</footer>\n";
    return o + page_tail();
}

} // namespace gyrf::core::report
