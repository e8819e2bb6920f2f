#include "report/imu_report.hpp"

#include "imu/param_formats.hpp"
#include "imu/sensor_axis.hpp"
#include "report/html_page.hpp"
#include "report/markup.hpp"
#include "report/svg_plot.hpp"
#include "util/error.hpp"

#include "gyrf/gyrf-version.h"
#include "util/number_text.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace gyrf::core::report {

namespace {

using imu::AxisCharacterisation;
using imu::ImuCharacterisation;

std::string base_name(const std::string &file)
{
    const std::size_t slash = file.find_last_of('/');
    return slash == std::string::npos ? file : file.substr(slash + 1);
}

std::string text_cell(const std::string &text) { return "<td>" + escape(text) + "</td>"; }

// Colours by sensor axis when the names give three different ones, else by order.
std::vector<int> colours_of(const std::vector<const AxisCharacterisation *> &axes, bool accelerometer)
{
    std::vector<int> colour(axes.size());
    bool seen[3] = {false, false, false}, distinct = true;
    for (std::size_t i = 0; i < axes.size(); ++i) {
        const int a = imu::sensor_axis_of_name(axes[i]->name, accelerometer);
        distinct = distinct && a >= 0 && !seen[a];
        if (a >= 0)
            seen[a] = true;
        colour[i] = a;
    }
    if (!distinct)
        for (std::size_t i = 0; i < axes.size(); ++i)
            colour[i] = static_cast<int>(i);
    return colour;
}

// The axes' rows of one sensor: JSON index, name and terms.
void terms_table(std::string &o, const ImuCharacterisation &c, bool accelerometer)
{
    const std::vector<AxisCharacterisation> &axes = accelerometer ? c.accel : c.gyro;
    if (axes.empty())
        return;
    const std::size_t first = accelerometer ? c.gyro.size() : 0; // the JSON's axes: gyro, then accelerometer
    const char *nu = accelerometer ? "m/s^2/sqrt(Hz)" : "rad/s/sqrt(Hz)";
    const char *ku = accelerometer ? "m/s^3/sqrt(Hz)" : "rad/s^2/sqrt(Hz)";
    const char *bu = accelerometer ? "m/s^2" : "rad/s";
    o += "<h3>" + std::string(accelerometer ? "Accelerometer" : "Gyroscope") + "</h3>\n";
    o += "<table class=\"terms\" id=\"terms-" + std::string(accelerometer ? "accelerometer" : "gyroscope") +
         "\"><thead><tr><th>axis</th><th>noise density N (" + escape(nu) + ")</th><th>N 1&sigma;</th>"
         "<th>random walk K (" + escape(ku) + ")</th><th>K 1&sigma;</th><th>bias instability (" + escape(bu) +
         ")</th><th>at &tau; (s)</th><th>fit: median error</th><th>fit: worst ratio</th><th>closed loop: median "
         "error</th><th>closed loop: worst ratio</th><th>record</th></tr></thead><tbody>\n";
    for (std::size_t i = 0; i < axes.size(); ++i) {
        const AxisCharacterisation &a = axes[i];
        const std::string j = "axes." + std::to_string(first + i) + ".";
        o += "<tr>" + text_cell(a.name);
        o += number_cell(a.N.resolved ? a.N.value : a.N.upper,
                         j + (a.N.resolved ? "noise_density.value" : "noise_density.upper"), a.N.resolved ? "" : "< ");
        o += a.N.resolved ? number_cell(a.N.sigma, j + "noise_density.sigma", "", 2) : "<td>unresolved</td>";
        o += number_cell(a.K.resolved ? a.K.value : a.K.upper,
                         j + (a.K.resolved ? "random_walk.value" : "random_walk.upper"), a.K.resolved ? "" : "< ");
        o += a.K.resolved ? number_cell(a.K.sigma, j + "random_walk.sigma", "", 2) : "<td>unresolved</td>";
        o += number_cell(a.bias_instability, j + "bias_instability.value", a.bi_resolved ? "" : "< ");
        o += a.bi_resolved ? number_cell(a.bi_tau, j + "bias_instability.tau", "", 3) : "<td>-</td>";
        o += number_cell(a.median_rel_error, j + "fit.median_rel_error", "", 3);
        o += number_cell(a.worst_ratio, j + "fit.worst_ratio", "", 3);
        o += number_cell(a.loop_median, j + "closed_loop.median_rel_error", "", 3);
        o += number_cell(a.loop_worst, j + "closed_loop.worst_ratio", "", 3);
        const double h = a.hours_needed;
        std::string rec = !a.hours_lower_bound && !std::isfinite(h) ? "long enough"
                          : std::isfinite(h) ? (a.hours_lower_bound ? "> " : "") + shown(h, 3) + " h for K +-20 %"
                          : std::isnan(h)    ? "longer (K unresolved)"
                                             : "K out of reach";
        o += text_cell(rec) + "</tr>\n";
    }
    o += "</tbody></table>\n";
}

void chosen_table(std::string &o, const ImuCharacterisation &c)
{
    o += "<table class=\"chosen\"><thead><tr><th>field</th><th>written</th><th>unit</th><th>from</th><th>worst axis</th>"
         "<th>mean of the axes</th></tr></thead><tbody>\n";
    auto row = [&](const char *key, bool accelerometer, bool random_walk, const char *unit) {
        const imu::Chosen v = c.chosen(accelerometer, random_walk);
        const imu::Chosen w = c.choose(accelerometer, random_walk, imu::Choice::worst);
        const imu::Chosen m = c.choose(accelerometer, random_walk, imu::Choice::mean);
        const std::string both = std::string("worst_and_mean.") + (accelerometer ? "accelerometer." : "gyroscope.") +
                                 (random_walk ? "random_walk." : "noise_density.");
        o += "<tr>" + text_cell(key) + number_cell(v.value * c.inflate, std::string(key) + ".written") +
             text_cell(unit) + text_cell(v.from + (v.resolved ? "" : " (upper bound)")) +
             number_cell(w.value, both + "worst.value") + number_cell(m.value, both + "mean.value") + "</tr>\n";
    };
    row("gyroscope_noise_density", false, false, "rad/s/sqrt(Hz)");
    row("gyroscope_random_walk", false, true, "rad/s^2/sqrt(Hz)");
    if (!c.accel.empty()) {
        row("accelerometer_noise_density", true, false, "m/s^2/sqrt(Hz)");
        row("accelerometer_random_walk", true, true, "m/s^3/sqrt(Hz)");
    }
    o += "</tbody></table>\n";
}

} // namespace

std::string sensor_plot_svg(const std::vector<const AxisCharacterisation *> &axes, bool accelerometer,
                            const std::string &id, const std::string &title)
{
    SvgPlot p;
    p.id = id;
    p.title = title;
    p.x_label = "averaging time \u03c4 (s)";
    p.y_label = std::string("Allan deviation (") + (accelerometer ? "m/s^2" : "rad/s") + ")";
    p.extend_to_1_and_3_s = true;
    const std::vector<int> colour = colours_of(axes, accelerometer);
    static const char *const kAxis[] = {"x", "y", "z"};
    p.legend.push_back({std::string("N (") + (accelerometer ? "m/s^2/sqrt(Hz)" : "rad/s/sqrt(Hz)") + "), K (" +
                            (accelerometer ? "m/s^3/sqrt(Hz)" : "rad/s^2/sqrt(Hz)") + ")",
                        ""});
    for (std::size_t i = 0; i < axes.size(); ++i) {
        const AxisCharacterisation &a = *axes[i];
        const char *strong = axis_colour(colour[i]), *pale = axis_band_colour(colour[i]);
        auto si = [&](const std::vector<double> &v) {
            std::vector<double> out(v.size());
            for (std::size_t k = 0; k < v.size(); ++k)
                out[k] = v[k] * a.to_si;
            return out;
        };
        p.bands.push_back({a.tau, si(a.lo), si(a.hi), pale});
        p.series.push_back({a.tau, si(a.dev), strong, LineStyle::solid, 2.0, "", a.name + " measured"});
        if (!a.model.empty())
            p.series.push_back({a.tau, si(a.model), strong, LineStyle::dashed, 1.5, "", a.name + " fitted model"});
        if (!a.sim_dev.empty())
            p.series.push_back({a.tau, si(a.sim_dev), strong, LineStyle::dotted, 2.0, "", a.name + " closed-loop simulation"});
        const double n = a.N.resolved ? a.N.value : a.N.upper, k = a.K.resolved ? a.K.value : a.K.upper;
        p.markers.push_back({1.0, n, 'd', strong, a.name + ": N " + (a.N.resolved ? "" : "< ") + shown(n)});
        p.markers.push_back({3.0, k, a.K.resolved ? 's' : 'o', strong, a.name + ": K " + (a.K.resolved ? "" : "< ") + shown(k)});
        const std::string which = colour[i] >= 0 && colour[i] < 3 && axes.size() <= 3 ? std::string(kAxis[colour[i]]) + "  " : "";
        p.legend.push_back({which + a.name + ": N " + (a.N.resolved ? "" : "< ") + shown(n, 3) + ", K " +
                                (a.K.resolved ? "" : "< ") + shown(k, 3),
                            strong, LineStyle::solid, pale});
    }
    p.legend.push_back({"measured, 68 % band", "#000", LineStyle::solid, "#d7d7d7"});
    p.legend.push_back({"fitted model", "#000", LineStyle::dashed});
    p.legend.push_back({"closed-loop simulation", "#000", LineStyle::dotted});
    p.legend.push_back({"N, read at \u03c4 = 1 s", "#000", LineStyle::solid, "", 'd'});
    p.legend.push_back({"K at \u03c4 = 3 s (open: upper bound)", "#000", LineStyle::solid, "", 's'});
    return render_svg(p);
}

std::string imu_report_html(const ImuCharacterisation &c, const std::string &title)
{
    if (c.gyro.empty())
        fail(ErrorKind::state, "no gyro axis yet: a report needs one");
    const imu::RecordInfo &r = c.record;
    std::string o = page_head(title.empty() ? "IMU noise report: " + base_name(r.file) : title);
    o += "<table class=\"meta\"><tbody>\n";
    o += "<tr><td>recording</td>" + text_cell(r.file) + "</tr>\n";
    if (!r.topic.empty())
        o += "<tr><td>topic</td>" + text_cell(r.topic) + "</tr>\n";
    o += "<tr><td>samples</td><td class=\"num\" data-json=\"samples\" data-value=\"" + std::to_string(c.samples()) +
         "\">" + std::to_string(c.samples()) + "</td></tr>\n";
    o += "<tr><td>rate (Hz)</td>" + number_cell(r.rate_hz, "rate_hz", "", 7) + "</tr>\n";
    o += "<tr><td>rate from</td>" + text_cell(r.rate_from_stamps ? "the time stamps" : "the options or the file") + "</tr>\n";
    o += "<tr><td>length (h)</td>" + number_cell(c.hours(), "hours", "", 4) + "</tr>\n";
    if (r.stamps) {
        const StampFigures &s = *r.stamps;
        o += "<tr><td>stamps</td><td>jitter " + shown(s.jitter_rms, 3) + " periods rms, " + std::to_string(s.late) +
             " late, longest step " + shown(s.longest_step_s, 3) + " s, " + std::to_string(s.gaps) + " gaps (" +
             std::to_string(s.missing) + " samples missing)" + (s.bursts ? ", host bursts" : "") + "</td></tr>\n";
    }
    o += "<tr><td>single-valued fields</td>" +
         text_cell(std::string(c.choice == imu::Choice::worst ? "the worst axis" : "the mean of the axes") +
                   (c.inflate != 1.0 ? ", inflated x" + general(c.inflate, 6) : "")) +
         "</tr>\n</tbody></table>\n";
    o += "<h2>Warnings</h2>\n";
    const std::vector<std::string> warnings = c.warnings();
    if (warnings.empty())
        o += "<p>none</p>\n";
    else {
        o += "<ul class=\"warnings\">\n";
        for (std::size_t i = 0; i < warnings.size(); ++i)
            o += "<li class=\"warning\" data-json=\"warnings." + std::to_string(i) + "\">" + escape(warnings[i]) + "</li>\n";
        o += "</ul>\n";
    }
    o += "<h2>Allan deviation</h2>\n";
    for (bool accelerometer : {false, true}) {
        const std::vector<AxisCharacterisation> &axes = accelerometer ? c.accel : c.gyro;
        if (axes.empty())
            continue;
        std::vector<const AxisCharacterisation *> ptrs;
        for (const AxisCharacterisation &a : axes)
            ptrs.push_back(&a);
        o += "<figure>" +
             sensor_plot_svg(ptrs, accelerometer, accelerometer ? "plot-accelerometer" : "plot-gyroscope",
                             accelerometer ? "accelerometer" : "gyroscope") +
             "</figure>\n";
    }
    o += "<h2>Noise terms per axis</h2>\n<p>68 % intervals (1&sigma;); &lt; marks an upper bound where the record does "
         "not resolve a term. Bias instability: the Allan floor / 0.664.</p>\n";
    terms_table(o, c, false);
    terms_table(o, c, true);
    o += "<h2>Values written</h2>\n";
    chosen_table(o, c);
    o += "<h2>Parameter files</h2>\n";
    // Each file in a section of its own, open but for the JSON summary (the
    // long one, with every curve: printed only when opened).
    for (int i = 0; const imu::ParamFormat *f = imu::find_param_format(i); ++i) {
        const std::string id = std::string("file-") + f->name;
        const bool open = std::string(f->name) != "json";
        o += std::string("<details class=\"param-file\"") + (open ? " open" : "") + "><summary><b>" +
             escape(f->file_name) + "</b> <small>(" + escape(f->description) + ")</small></summary>\n<button "
             "class=\"copy\" data-target=\"" + id + "\">copy</button>\n<pre id=\"" + id + "\">" + escape(f->write(c)) +
             "</pre></details>\n";
    }
    o += "<footer>Written by libgyrf " GYRF_VERSION_STRING ". Conventions of each file: docs/imu-params.md; the "
         "statistics: docs/allan.md.</footer>\n";
    return o + page_tail();
}

} // namespace gyrf::core::report
