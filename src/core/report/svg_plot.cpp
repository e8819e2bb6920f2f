#include "report/svg_plot.hpp"

#include "report/markup.hpp"
#include "util/number_text.hpp"

#include <algorithm>
#include <cmath>

namespace gyrf::core::report {

namespace {

// The same colours as the gyrf tool's PNG plots: x, y, z red, green, blue,
// then three for channels that name no axis.
const char *const kStrong[] = {"#d22828", "#1e9632", "#1e50d2", "#8c3caa", "#e68214", "#5a5a5a"};
const char *const kPale[] = {"#f8c8c8", "#c8ecd0", "#c8d4f8", "#e1cdf0", "#fadebe", "#d7d7d7"};
constexpr int kColours = 6;

// Coordinates with two decimals: enough for a screen or a printed page,
// and a lot's 600 curves stay a few hundred kilobytes.
std::string c2(double v) { return fixed(v, 2); }

const char *dash_of(LineStyle s)
{
    return s == LineStyle::dashed ? " stroke-dasharray=\"7 4\"" : s == LineStyle::dotted ? " stroke-dasharray=\"1.5 3\" stroke-linecap=\"round\"" : "";
}

struct Frame {
    double left, top, width, height; // the data area, px
    double x0, x1, y0, y1;           // log10 ranges
    double px(double x) const { return left + (std::log10(x) - x0) / (x1 - x0) * width; }
    double py(double y) const { return top + (y1 - std::log10(y)) / (y1 - y0) * height; }
};

bool drawable(double x, double y) { return x > 0.0 && y > 0.0 && std::isfinite(x) && std::isfinite(y); }

std::string superscript_power(int k)
{
    return "10<tspan dy=\"-6\" font-size=\"9\">" + std::to_string(k) + "</tspan>";
}

void marker_svg(std::string &o, double x, double y, char shape, const std::string &colour, const std::string &tip)
{
    const double r = 6.0;
    std::string path;
    if (shape == 'd')
        path = "M" + c2(x - r) + " " + c2(y) + "L" + c2(x) + " " + c2(y - r) + "L" + c2(x + r) + " " + c2(y) + "L" +
               c2(x) + " " + c2(y + r) + "Z";
    else
        path = "M" + c2(x - 0.8 * r) + " " + c2(y - 0.8 * r) + "h" + c2(1.6 * r) + "v" + c2(1.6 * r) + "h" +
               c2(-1.6 * r) + "Z";
    const bool open = shape == 'o';
    o += "<path d=\"" + path + "\" fill=\"" + (open ? std::string("white") : colour) + "\" stroke=\"" +
         (open ? colour : std::string("#000")) + "\" stroke-width=\"" + (open ? "2" : "1") + "\">";
    if (!tip.empty())
        o += "<title>" + escape(tip) + "</title>";
    o += "</path>";
}

} // namespace

const char *axis_colour(int a) { return kStrong[((a % kColours) + kColours) % kColours]; }
const char *axis_band_colour(int a) { return kPale[((a % kColours) + kColours) % kColours]; }

std::string render_svg(const SvgPlot &p)
{
    double xmin = INFINITY, xmax = 0.0, ymin = INFINITY, ymax = 0.0;
    auto take = [&](double x, double y) {
        if (!drawable(x, y))
            return;
        xmin = std::min(xmin, x);
        xmax = std::max(xmax, x);
        ymin = std::min(ymin, y);
        ymax = std::max(ymax, y);
    };
    for (const SvgSeries &s : p.series)
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
            take(s.x[i], s.y[i]);
    for (const SvgBand &b : p.bands)
        for (std::size_t i = 0; i < b.x.size() && i < b.lo.size() && i < b.hi.size(); ++i) {
            take(b.x[i], b.lo[i]);
            take(b.x[i], b.hi[i]);
        }
    for (const SvgMarker &m : p.markers)
        take(m.x, m.y);
    const bool legend = !p.legend.empty();
    const double legend_width = legend ? 300.0 : 0.0;
    std::string o = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + std::to_string(p.width) + " " +
                    std::to_string(p.height) + "\" width=\"" + std::to_string(p.width) + "\" height=\"" +
                    std::to_string(p.height) + "\" role=\"img\" aria-label=\"" + escape(p.title) +
                    "\" font-family=\"sans-serif\" font-size=\"12\">";
    o += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>";
    o += "<text x=\"70\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" + escape(p.title) + "</text>";
    if (!(xmax > xmin) || !(ymax > ymin)) {
        o += "<text x=\"70\" y=\"60\">nothing to plot (fewer than two points)</text></svg>";
        return o;
    }
    if (p.extend_to_1_and_3_s) {
        xmin = std::min(xmin, 1.0);
        xmax = std::max(xmax, 3.0);
    }
    Frame f;
    f.left = 70.0;
    f.top = 34.0;
    f.width = p.width - f.left - 20.0 - legend_width;
    f.height = p.height - f.top - 48.0;
    f.x0 = std::floor(std::log10(xmin));
    f.x1 = std::ceil(std::log10(xmax));
    // End labels need room at the right: a third of a decade per 10 characters.
    std::size_t longest_label = 0;
    for (const SvgSeries &s : p.series)
        longest_label = std::max(longest_label, s.end_label.size());
    if (longest_label > 0)
        f.width -= 6.5 * static_cast<double>(longest_label) + 10.0;
    f.y0 = std::floor(std::log10(ymin));
    f.y1 = std::ceil(std::log10(ymax));
    if (f.x1 - f.x0 < 1.0)
        f.x1 = f.x0 + 1.0;
    if (f.y1 - f.y0 < 1.0)
        f.y1 = f.y0 + 1.0;

    // Grid and ticks: decades labelled, 2..9 lighter.
    o += "<g stroke=\"#e4e4e4\" stroke-width=\"1\">";
    for (int k = static_cast<int>(f.x0); k < static_cast<int>(f.x1); ++k)
        for (int m = 2; m <= 9; ++m) {
            const double x = f.px(m * std::pow(10.0, k));
            o += "<line x1=\"" + c2(x) + "\" y1=\"" + c2(f.top) + "\" x2=\"" + c2(x) + "\" y2=\"" + c2(f.top + f.height) + "\"/>";
        }
    for (int k = static_cast<int>(f.y0); k < static_cast<int>(f.y1); ++k)
        for (int m = 2; m <= 9; ++m) {
            const double y = f.py(m * std::pow(10.0, k));
            o += "<line x1=\"" + c2(f.left) + "\" y1=\"" + c2(y) + "\" x2=\"" + c2(f.left + f.width) + "\" y2=\"" + c2(y) + "\"/>";
        }
    o += "</g><g stroke=\"#b4b4b4\" stroke-width=\"1\">";
    for (int k = static_cast<int>(f.x0); k <= static_cast<int>(f.x1); ++k) {
        const double x = f.px(std::pow(10.0, k));
        o += "<line x1=\"" + c2(x) + "\" y1=\"" + c2(f.top) + "\" x2=\"" + c2(x) + "\" y2=\"" + c2(f.top + f.height) + "\"/>";
    }
    for (int k = static_cast<int>(f.y0); k <= static_cast<int>(f.y1); ++k) {
        const double y = f.py(std::pow(10.0, k));
        o += "<line x1=\"" + c2(f.left) + "\" y1=\"" + c2(y) + "\" x2=\"" + c2(f.left + f.width) + "\" y2=\"" + c2(y) + "\"/>";
    }
    o += "</g><g>";
    for (int k = static_cast<int>(f.x0); k <= static_cast<int>(f.x1); ++k)
        o += "<text x=\"" + c2(f.px(std::pow(10.0, k))) + "\" y=\"" + c2(f.top + f.height + 18) +
             "\" text-anchor=\"middle\">" + superscript_power(k) + "</text>";
    for (int k = static_cast<int>(f.y0); k <= static_cast<int>(f.y1); ++k)
        o += "<text x=\"" + c2(f.left - 6) + "\" y=\"" + c2(f.py(std::pow(10.0, k)) + 4) + "\" text-anchor=\"end\">" +
             superscript_power(k) + "</text>";
    o += "</g>";
    o += "<text x=\"" + c2(f.left + f.width / 2) + "\" y=\"" + c2(p.height - 8.0) + "\" text-anchor=\"middle\">" +
         escape(p.x_label) + "</text>";
    o += "<text transform=\"translate(16 " + c2(f.top + f.height / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
         escape(p.y_label) + "</text>";
    // The data, clipped to the frame.
    o += "<defs><clipPath id=\"" + p.id + "-frame\"><rect x=\"" + c2(f.left) + "\" y=\"" + c2(f.top) + "\" width=\"" + c2(f.width) +
         "\" height=\"" + c2(f.height) + "\"/></clipPath></defs><g clip-path=\"url(#" + p.id + "-frame)\">";
    for (const SvgBand &b : p.bands) {
        std::string upper, lower;
        for (std::size_t i = 0; i < b.x.size() && i < b.lo.size() && i < b.hi.size(); ++i)
            if (drawable(b.x[i], b.lo[i]) && drawable(b.x[i], b.hi[i])) {
                upper += (upper.empty() ? "M" : "L") + c2(f.px(b.x[i])) + " " + c2(f.py(b.hi[i]));
                lower = "L" + c2(f.px(b.x[i])) + " " + c2(f.py(b.lo[i])) + lower;
            }
        if (!upper.empty())
            o += "<path d=\"" + upper + lower + "Z\" fill=\"" + b.colour + "\" fill-opacity=\"0.6\" stroke=\"none\"/>";
    }
    for (const SvgSeries &s : p.series) {
        std::string d;
        bool pen = false;
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (!drawable(s.x[i], s.y[i])) {
                pen = false;
                continue;
            }
            d += (pen ? "L" : "M") + c2(f.px(s.x[i])) + " " + c2(f.py(s.y[i]));
            pen = true;
        }
        if (d.empty())
            continue;
        o += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + s.colour + "\" stroke-width=\"" + fixed(s.width, 1) + "\"" +
             dash_of(s.style) + ">";
        if (!s.tooltip.empty())
            o += "<title>" + escape(s.tooltip) + "</title>";
        o += "</path>";
    }
    o += "</g>";
    for (const SvgMarker &m : p.markers)
        if (drawable(m.x, m.y))
            marker_svg(o, f.px(m.x), f.py(m.y), m.shape, m.colour, m.tooltip);
    // End labels, moved apart where they would overlap.
    struct EndLabel {
        double x, y;
        const SvgSeries *s;
    };
    std::vector<EndLabel> ends;
    for (const SvgSeries &s : p.series) {
        if (s.end_label.empty())
            continue;
        for (std::size_t i = std::min(s.x.size(), s.y.size()); i-- > 0;)
            if (drawable(s.x[i], s.y[i])) {
                ends.push_back({f.px(s.x[i]), f.py(s.y[i]), &s});
                break;
            }
    }
    std::sort(ends.begin(), ends.end(), [](const EndLabel &a, const EndLabel &b) { return a.y < b.y; });
    double last = -INFINITY;
    for (const EndLabel &e : ends) {
        const double y = std::max(e.y, last + 12.0);
        last = y;
        o += "<line x1=\"" + c2(e.x) + "\" y1=\"" + c2(e.y) + "\" x2=\"" + c2(e.x + 8) + "\" y2=\"" + c2(y) +
             "\" stroke=\"" + e.s->colour + "\" stroke-width=\"0.8\"/>";
        o += "<text x=\"" + c2(e.x + 10) + "\" y=\"" + c2(y + 4) + "\" font-size=\"10\" fill=\"" + e.s->colour + "\">" +
             escape(e.s->end_label) + "</text>";
    }
    o += "<rect x=\"" + c2(f.left) + "\" y=\"" + c2(f.top) + "\" width=\"" + c2(f.width) + "\" height=\"" +
         c2(f.height) + "\" fill=\"none\" stroke=\"#000\"/>";
    if (legend) {
        const double lx = p.width - legend_width + 10.0, ly = f.top;
        const double row_h = 18.0, h = row_h * static_cast<double>(p.legend.size()) + 10.0;
        o += "<g><rect x=\"" + c2(lx) + "\" y=\"" + c2(ly) + "\" width=\"" + c2(legend_width - 20.0) + "\" height=\"" +
             c2(h) + "\" fill=\"white\" stroke=\"#b4b4b4\"/>";
        for (std::size_t i = 0; i < p.legend.size(); ++i) {
            const SvgLegendRow &r = p.legend[i];
            const double y = ly + 14.0 + row_h * static_cast<double>(i);
            const bool sample = !r.colour.empty();
            if (!r.band.empty())
                o += "<rect x=\"" + c2(lx + 8) + "\" y=\"" + c2(y - 9) + "\" width=\"28\" height=\"10\" fill=\"" + r.band +
                     "\"/>";
            if (sample && r.marker)
                marker_svg(o, lx + 22, y - 4, r.marker, r.colour, "");
            else if (sample)
                o += "<line x1=\"" + c2(lx + 8) + "\" y1=\"" + c2(y - 4) + "\" x2=\"" + c2(lx + 36) + "\" y2=\"" +
                     c2(y - 4) + "\" stroke=\"" + r.colour + "\" stroke-width=\"2\"" + dash_of(r.style) + "/>";
            o += "<text x=\"" + c2(lx + (sample ? 44.0 : 8.0)) + "\" y=\"" + c2(y) + "\">" + escape(r.text) + "</text>";
        }
        o += "</g>";
    }
    o += "</svg>";
    return o;
}

} // namespace gyrf::core::report
