#include "plot.hpp"

#include "common.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#ifdef GYRF_HAVE_PLPLOT
#include <plplot.h>
#endif

namespace gyrf_tool {

namespace {
// The PLplot cairo device for a file name, or nullptr.
const char *device_for(const std::string &file)
{
    const std::size_t dot = file.rfind('.');
    std::string ext = dot == std::string::npos ? "" : file.substr(dot + 1);
    for (char &c : ext)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == "png" ? "pngcairo" : ext == "svg" ? "svgcairo" : ext == "pdf" ? "pdfcairo" : nullptr;
}
} // namespace

void check_plot_target(const std::string &file)
{
    if (file.empty())
        return;
    if (!device_for(file))
        throw CommandError{2, "--plot " + file + ": the file name must end in .png, .svg or .pdf"};
    if (!plots_available())
        throw CommandError{1, "--plot: this gyrf was built without PLplot (libplplot-dev)"};
}

#ifndef GYRF_HAVE_PLPLOT

bool plots_available() { return false; }
static void no_plplot() { throw CommandError{1, "--plot: this gyrf was built without PLplot (libplplot-dev)"}; }
void write_allan_plot(const std::string &, const AllanPlot &) { no_plplot(); }
void write_imu_plot(const std::string &, const ImuPlot &) { no_plplot(); }
void write_filter_plot(const std::string &, const FilterPlot &) { no_plplot(); }
void write_identify_plot(const std::string &, const std::string &, const std::vector<IdentifyPlot> &) { no_plplot(); }
void write_lot_plot(const std::string &, const LotPlot &) { no_plplot(); }

#else

bool plots_available() { return true; }

namespace {

// Colour map 0 of every plot: background, ink, then one strong and one pale
// colour per curve (bands use the pale one).
enum Colour { kBackground = 0, kInk = 1, kGrey = 2, kFirstCurve = 3 };
constexpr int kCurveColours = 4;
const int kStrong[kCurveColours][3] = {{31, 90, 180}, {200, 60, 40}, {40, 140, 60}, {130, 60, 160}};
const int kPale[kCurveColours][3] = {{190, 210, 240}, {245, 200, 190}, {195, 230, 200}, {220, 200, 235}};
int strong(std::size_t i) { return kFirstCurve + 2 * static_cast<int>(i % kCurveColours); }
int pale(std::size_t i) { return strong(i) + 1; }

// The sensor axes' colours, the robotics convention (x red, y green, z
// blue), then three for channels that name no axis; each strong and pale.
constexpr int kFirstAxisColour = kFirstCurve + 2 * kCurveColours;
constexpr int kAxisColours = 6;
const int kAxisStrong[kAxisColours][3] = {{210, 40, 40}, {30, 150, 50}, {30, 80, 210},
                                          {140, 60, 170}, {230, 130, 20}, {90, 90, 90}};
const int kAxisPale[kAxisColours][3] = {{248, 200, 200}, {200, 236, 205}, {200, 212, 248},
                                        {225, 205, 240}, {250, 222, 190}, {215, 215, 215}};
int axis_strong(int i) { return kFirstAxisColour + 2 * (i % kAxisColours); }
int axis_pale(int i) { return axis_strong(i) + 1; }

// Device and output file from the extension; pixel size (PNG) or points.
struct Page {
    Page(const std::string &file, int nx, int ny, int width, int height)
    {
        file_ = file;
        check_plot_target(file);
        const char *dev = device_for(file);
        const bool png = std::string(dev) == "pngcairo";
        if (FILE *f = std::fopen(file.c_str(), "wb"))
            std::fclose(f);
        else
            throw CommandError{2, "--plot " + file + ": cannot write the file"};
        plsdev(dev);
        plsfnam(file.c_str());
        plspage(png ? 0.0 : 90.0, png ? 0.0 : 90.0, width, height, 0, 0);
        plscmap0n(kFirstAxisColour + 2 * kAxisColours);
        plscol0(kBackground, 255, 255, 255);
        plscol0(kInk, 0, 0, 0);
        plscol0(kGrey, 150, 150, 150);
        for (int i = 0; i < kCurveColours; ++i) {
            plscol0(kFirstCurve + 2 * i, kStrong[i][0], kStrong[i][1], kStrong[i][2]);
            plscol0(kFirstCurve + 2 * i + 1, kPale[i][0], kPale[i][1], kPale[i][2]);
        }
        for (int i = 0; i < kAxisColours; ++i) {
            plscol0(kFirstAxisColour + 2 * i, kAxisStrong[i][0], kAxisStrong[i][1], kAxisStrong[i][2]);
            plscol0(kFirstAxisColour + 2 * i + 1, kAxisPale[i][0], kAxisPale[i][1], kAxisPale[i][2]);
        }
        plssub(nx, ny);
        plinit();
        plfontld(1);
        plschr(0.0, ny > 1 ? 0.85 : 1.0);
    }
    ~Page()
    {
        if (!finished_)
            plend();
    }
    // Ends the plot and checks the file PLplot wrote (PLplot reports no write
    // errors): it must end as its format ends (PNG IEND chunk, "</svg>",
    // "%%EOF"). A file cut short (disk full, a size limit) is removed and the
    // failure reported.
    void finish()
    {
        plend();
        finished_ = true;
        std::string tail;
        if (FILE *f = std::fopen(file_.c_str(), "rb")) {
            std::fseek(f, 0, SEEK_END);
            const long size = std::ftell(f);
            std::fseek(f, size > 64 ? size - 64 : 0, SEEK_SET);
            char buf[64];
            tail.assign(buf, std::fread(buf, 1, sizeof buf, f));
            std::fclose(f);
        }
        const std::string dev = device_for(file_);
        const char *end = dev == "pngcairo" ? "IEND" : dev == "svg" || dev == "svgcairo" ? "</svg>" : "%%EOF";
        if (tail.find(end) == std::string::npos) {
            std::remove(file_.c_str());
            throw CommandError{1, "--plot " + file_ + ": writing failed (disk full or a file-size limit?); the "
                                                      "incomplete file was removed"};
        }
    }
    Page(const Page &) = delete;
    Page &operator=(const Page &) = delete;

private:
    std::string file_;
    bool finished_ = false;
};

// Line styles beyond PLplot's eight: a clear dash and a dot (marks and
// spaces in micrometres, PLplot's plstyl unit).
constexpr int kDashed = -1, kDotted = -2;

void set_style(int style)
{
    if (style == kDashed) {
        const PLINT mark = 4500, space = 2500;
        plstyl(1, &mark, &space);
    } else if (style == kDotted) {
        const PLINT mark = 700, space = 1300;
        plstyl(1, &mark, &space);
    } else {
        pllsty(style);
    }
}

void line(const std::vector<double> &x, const std::vector<double> &y, int colour, int style = 1, double width = 1.5)
{
    plcol0(colour);
    set_style(style);
    plwidth(width);
    plline(static_cast<PLINT>(x.size()), x.data(), y.data());
    pllsty(1);
    plwidth(1.0);
}

// A filled band between lower and upper over x (a closed polygon).
void band(const std::vector<double> &x, const std::vector<double> &lo, const std::vector<double> &hi, int colour)
{
    std::vector<double> px, py;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (std::isfinite(lo[i]) && std::isfinite(hi[i])) {
            px.push_back(x[i]);
            py.push_back(hi[i]);
        }
    for (std::size_t i = x.size(); i-- > 0;)
        if (std::isfinite(lo[i]) && std::isfinite(hi[i])) {
            px.push_back(x[i]);
            py.push_back(lo[i]);
        }
    if (px.size() < 3)
        return;
    plcol0(colour);
    plfill(static_cast<PLINT>(px.size()), px.data(), py.data());
}

struct LegendEntry {
    std::string text;
    int colour;
    int style;          // line style (1 solid, 2 dashed, kDashed, kDotted) or 0 for a colour box
    int box_colour = -1; // >= 0: a colour box behind the line (a curve and its band in one entry)
    std::string symbol = {}; // a glyph instead of a line ("" none); style -9: text alone
};
constexpr int kTextOnly = -9;

void legend(const std::vector<LegendEntry> &entries, PLINT position)
{
    const auto n = static_cast<PLINT>(entries.size());
    std::vector<PLINT> opts, text_colours, box_colours, box_patterns, line_colours, line_styles, symbol_colours,
        symbol_numbers;
    std::vector<PLFLT> box_scales, box_widths, line_widths, symbol_scales;
    std::vector<const char *> texts, symbols;
    bool any_symbol = false;
    for (const auto &e : entries) {
        any_symbol = any_symbol || !e.symbol.empty();
        opts.push_back(e.style == kTextOnly ? PL_LEGEND_NONE
                       : !e.symbol.empty()  ? PL_LEGEND_SYMBOL
                       : e.style == 0       ? PL_LEGEND_COLOR_BOX
                       : e.box_colour >= 0  ? (PL_LEGEND_LINE | PL_LEGEND_COLOR_BOX)
                                            : PL_LEGEND_LINE);
        symbol_colours.push_back(e.colour);
        symbol_numbers.push_back(1);
        symbol_scales.push_back(1.0);
        symbols.push_back(e.symbol.empty() ? "" : e.symbol.c_str());
        text_colours.push_back(kInk);
        texts.push_back(e.text.c_str());
        box_colours.push_back(e.box_colour >= 0 ? e.box_colour : e.colour);
        box_patterns.push_back(0);
        box_scales.push_back(0.8);
        box_widths.push_back(1.0);
        line_colours.push_back(e.colour);
        line_styles.push_back(e.style <= 0 ? 1 : e.style);
        line_widths.push_back(1.5);
    }
    PLFLT width = 0.0, height = 0.0;
    plcol0(kInk);
    pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, 0.02, 0.01, 0.06,
             kBackground, kGrey, 1, 0, 0, n, opts.data(), 0.8, 0.65, 1.6, 0.0, text_colours.data(), texts.data(),
             box_colours.data(), box_patterns.data(), box_scales.data(), box_widths.data(), line_colours.data(),
             line_styles.data(), line_widths.data(), any_symbol ? symbol_colours.data() : nullptr,
             any_symbol ? symbol_scales.data() : nullptr, any_symbol ? symbol_numbers.data() : nullptr,
             any_symbol ? symbols.data() : nullptr);
}

// The world window of a log-log panel (log10 ranges) with its grid and its
// labelled box, in the viewport set before.
void log_log_frame(double x0, double x1, double y0, double y1)
{
    plwind(x0, x1, y0, y1);
    plcol0(kGrey);
    plbox("ghl", 0.0, 0, "ghl", 0.0, 0); // log grid
    plcol0(kInk);
    plbox("bcnstl", 0.0, 0, "bcnstlv", 0.0, 0);
}

std::vector<double> log10_of(const std::vector<double> &v)
{
    std::vector<double> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        out[i] = v[i] > 0.0 ? std::log10(v[i]) : std::nan("");
    return out;
}

// The IEEE 952 asymptote of term k: sigma(tau) of that term alone.
double asymptote(int k, double value, double tau)
{
    switch (k) {
    case 0: return std::sqrt(3.0) * value / tau;
    case 1: return value / std::sqrt(tau);
    case 2: return std::sqrt(2.0 * std::log(2.0) / M_PI) * value;
    case 3: return value * std::sqrt(tau / 3.0);
    default: return value * tau / std::sqrt(2.0);
    }
}

} // namespace

namespace {

// The taus and deviations a plot must hold: every curve's with its band.
struct Extent {
    double tmin = INFINITY, tmax = 0.0, dmin = INFINITY, dmax = 0.0;
    void take_dev(double d)
    {
        if (d > 0.0 && std::isfinite(d)) {
            dmin = std::min(dmin, d);
            dmax = std::max(dmax, d);
        }
    }
    void take_curve(const std::vector<double> &tau, const std::vector<double> &dev, const std::vector<double> &lo,
                    const std::vector<double> &hi)
    {
        for (std::size_t i = 0; i < tau.size(); ++i) {
            tmin = std::min(tmin, tau[i]);
            tmax = std::max(tmax, tau[i]);
            for (double d : {dev[i], lo[i], hi[i]})
                take_dev(d);
        }
    }
};

} // namespace

void write_allan_plot(const std::string &file, const AllanPlot &p)
{
    Extent e;
    for (const auto &c : p.curves)
        e.take_curve(c.tau, c.dev, c.lo, c.hi);
    const double tmin = e.tmin, tmax = e.tmax, dmin = e.dmin, dmax = e.dmax;
    if (!(tmax > tmin) || !(dmax > dmin))
        throw CommandError{1, "--plot: nothing to plot (fewer than two taus)"};
    Page page(file, 1, 1, 1400, 800);
    const double x0 = std::floor(std::log10(tmin) * 4.0) / 4.0, x1 = std::ceil(std::log10(tmax) * 4.0) / 4.0;
    const double y0 = std::floor(std::log10(dmin) * 4.0) / 4.0 - 0.25, y1 = std::ceil(std::log10(dmax) * 4.0) / 4.0 + 0.25;
    // The data area over two thirds of the width, a short legend beside it (per
    // curve: the curve with its band, its fitted model); the values of the
    // resolved terms in a block at the lower left of the data area, where an
    // Allan curve (falling from the upper left) leaves room; the asymptotes
    // drawn thin, without entries.
    pladv(0);
    plschr(0.0, 0.85);
    plvpor(0.1, 0.74, 0.11, 0.91);
    log_log_frame(x0, x1, y0, y1);
    pllab("averaging time #gt (s)", (p.stat + " #gs(#gt) (" + p.unit + ")").c_str(), p.title.c_str());
    std::vector<LegendEntry> entries;
    // The asymptotes are those of the Allan family (IEEE 952); other
    // statistics respond differently, so only their fitted model is drawn.
    const bool allan_family = p.stat == "oadev" || p.stat == "adev";
    for (std::size_t ci = 0; ci < p.curves.size(); ++ci)
        band(log10_of(p.curves[ci].tau), log10_of(p.curves[ci].lo), log10_of(p.curves[ci].hi), pale(ci));
    for (std::size_t ci = 0; ci < p.curves.size(); ++ci) {
        const AllanCurve &c = p.curves[ci];
        line(log10_of(c.tau), log10_of(c.dev), strong(ci), 1, 2.0);
        entries.push_back({c.label + ", " + p.ci_label + " band", strong(ci), 1, pale(ci)});
        std::string values;
        for (int k = 0; k < 5; ++k) {
            if (!(c.terms[static_cast<std::size_t>(k)] > 0.0))
                continue; // absent, or not resolved by the record (left out by the caller)
            values += (values.empty() ? "" : ",  ") + c.term_labels[static_cast<std::size_t>(k)];
            if (!allan_family)
                continue;
            std::vector<double> x, y;
            for (int s = 0; s <= 60; ++s) {
                const double lx = x0 + (x1 - x0) * s / 60.0;
                x.push_back(lx);
                y.push_back(std::log10(asymptote(k, c.terms[static_cast<std::size_t>(k)], std::pow(10.0, lx))));
            }
            line(x, y, strong(ci), 2, 0.8);
        }
        const bool has_model = std::any_of(c.model.begin(), c.model.end(), [](double v) { return v > 0.0; });
        if (has_model) { // the whole fitted model: where it leaves the band, the fit is poor
            // Black for a single curve, so it stands apart from the asymptotes in the curve's colour.
            const int colour = p.curves.size() == 1 ? kInk : strong(ci);
            line(log10_of(c.tau), log10_of(c.model), colour, 6, 2.5);
            entries.push_back({c.label + " fitted model", colour, 6});
        }
        std::vector<double> st, sd; // the closed-loop simulation where it has a value
        for (std::size_t i = 0; i < c.simulated.size() && i < c.tau.size(); ++i)
            if (c.simulated[i] > 0.0) {
                st.push_back(c.tau[i]);
                sd.push_back(c.simulated[i]);
            }
        if (st.size() >= 2) {
            line(log10_of(st), log10_of(sd), strong(ci), 3, 1.5);
            entries.push_back({c.label + " simulated", strong(ci), 3});
        }
        if (!values.empty()) {
            plcol0(strong(ci));
            plschr(0.0, 0.7);
            plptex(x0 + 0.02 * (x1 - x0), y0 + (0.04 + 0.055 * static_cast<double>(p.curves.size() - 1 - ci)) * (y1 - y0),
                   1.0, 0.0, 0.0, (c.label + ": " + values).c_str());
            plschr(0.0, 0.85);
        }
        // Where the two datasheet numbers are read: N on its asymptote at
        // tau = 1 s, bias instability at the floor of the curve.
        auto marker = [&](double tau, double dev, const char *text) {
            if (!(tau > 0.0 && dev > 0.0))
                return;
            const double lx = std::log10(tau), ly = std::log10(dev), r = 0.018 * (x1 - x0), ry = 0.018 * (y1 - y0) * 1.4;
            const double dx[5] = {lx - r, lx, lx + r, lx, lx - r}, dy[5] = {ly, ly + ry, ly, ly - ry, ly};
            plcol0(strong(ci));
            plfill(4, dx, dy);
            plcol0(kInk);
            plline(5, dx, dy);
            // The label on the side with room: right of the marker in the
            // left half of the plot, left of it in the right half.
            const bool right_half = lx > 0.5 * (x0 + x1);
            plptex(right_half ? lx - 1.4 * r : lx + 1.4 * r, ly + ry, 1.0, 0.0, right_half ? 1.0 : 0.0, text);
        };
        if (allan_family && c.terms[1] > 0.0)
            marker(1.0, c.terms[1], ci == 0 ? "N (#gt = 1 s)" : "");
        marker(c.floor_tau, c.floor_dev, ci == 0 ? "floor: bias instability" : "");
    }
    legend(entries, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE);
    page.finish();
}

namespace {

// One row of a legend drawn by hand (pllegend knows only PLplot's eight
// line styles, not the dash and the dot the IMU plot tells apart): a line
// sample in a style over an optional band box, a diamond or square marker,
// or text alone.
struct LegendRow {
    std::string text;
    int colour = kInk;
    int style = kTextOnly; // a line style, or kTextOnly
    int band = -1;         // >= 0: a pale box behind the line sample
    char marker = 0;       // 'd' diamond, 's' square, 'o' an open square (an upper bound)
};

// A filled marker centred at (x, y) in world coordinates; r, ry its half sizes.
void marker_at(double x, double y, double r, double ry, char kind, int colour)
{
    std::vector<double> dx, dy;
    if (kind == 'd') {
        dx = {x - r, x, x + r, x, x - r};
        dy = {y, y + ry, y, y - ry, y};
    } else {
        const double q = 0.8 * r, qy = 0.8 * ry;
        dx = {x - q, x + q, x + q, x - q, x - q};
        dy = {y - qy, y - qy, y + qy, y + qy, y - qy};
    }
    if (kind != 'o') {
        plcol0(colour);
        plfill(4, dx.data(), dy.data());
    }
    plcol0(kind == 'o' ? colour : kInk);
    plwidth(kind == 'o' ? 2.0 : 1.0);
    plline(5, dx.data(), dy.data());
    plwidth(1.0);
}

// The rows in a framed box in the normalised subpage rectangle [l, r] x [b, t].
void hand_legend(const std::vector<LegendRow> &rows, double l, double r, double b, double t)
{
    plvpor(l, r, b, t);
    plwind(0.0, 1.0, 0.0, 1.0);
    const double step = 1.0 / (static_cast<double>(rows.size()) + 0.6);
    plcol0(kBackground);
    const double bx[4] = {0, 1, 1, 0}, by[4] = {0, 0, 1, 1};
    plfill(4, bx, by);
    plcol0(kGrey);
    const double fx[5] = {0, 1, 1, 0, 0}, fy[5] = {0, 0, 1, 1, 0};
    plline(5, fx, fy);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const LegendRow &row = rows[i];
        const double y = 1.0 - step * (static_cast<double>(i) + 0.8);
        const bool sample = row.style != kTextOnly || row.marker;
        if (row.band >= 0) {
            const double px[4] = {0.03, 0.17, 0.17, 0.03}, py[4] = {y - 0.3 * step, y - 0.3 * step, y + 0.3 * step,
                                                                   y + 0.3 * step};
            plcol0(row.band);
            plfill(4, px, py);
        }
        if (row.style != kTextOnly)
            line({0.03, 0.17}, {y, y}, row.colour, row.style, 2.0);
        if (row.marker)
            marker_at(0.10, y, 0.025, 0.3 * step, row.marker, row.colour);
        plcol0(kInk);
        plptex(sample ? 0.2 : 0.03, y - 0.12 * step, 1.0, 0.0, 0.0, row.text.c_str());
    }
}

// Greek tau and sigma for PLplot's text escapes; "sqrt(Hz)" as the root sign.
std::string plot_unit(std::string unit)
{
    for (const auto &[from, to] : {std::pair<std::string, std::string>{"sqrt(Hz)", "#(2267)Hz"},
                                   {"^2", "#u2#d"}, {"^3", "#u3#d"}}) {
        for (std::size_t at = unit.find(from); at != std::string::npos; at = unit.find(from, at + to.size()))
            unit.replace(at, from.size(), to);
    }
    return unit;
}

// Three digits in the shortest exponent form: 2.20e-4, not 0.00022 or 2.20e-04.
std::string short_number(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.2e", v);
    std::string t = b;
    const std::size_t e = t.find('e');
    if (e != std::string::npos) {
        std::string exp = t.substr(e + 1);
        const bool negative = !exp.empty() && exp[0] == '-';
        if (!exp.empty() && (exp[0] == '-' || exp[0] == '+'))
            exp.erase(0, 1);
        while (exp.size() > 1 && exp[0] == '0')
            exp.erase(0, 1);
        t = t.substr(0, e) + "e" + (negative ? "-" : "") + exp;
    }
    return t;
}

} // namespace

void write_imu_plot(const std::string &file, const ImuPlot &p)
{
    if (p.panels.empty())
        throw CommandError{1, "--plot: nothing to plot (no axis)"};
    const int panels = static_cast<int>(p.panels.size());
    Page page(file, 1, panels, 1400, 640 * panels + 40);
    for (std::size_t pi = 0; pi < p.panels.size(); ++pi) {
        const ImuPlotPanel &panel = p.panels[pi];
        Extent e;
        bool marks = false;
        for (const ImuPlotAxis &a : panel.axes) {
            e.take_curve(a.tau, a.dev, a.lo, a.hi);
            for (double v : {a.n, a.k}) {
                marks = marks || (v > 0.0 && std::isfinite(v));
                e.take_dev(v);
            }
        }
        double tmin = e.tmin, tmax = e.tmax;
        const double dmin = e.dmin, dmax = e.dmax;
        pladv(0);
        if (!(tmax > tmin) || !(dmax > dmin))
            continue;
        if (marks) { // the reading points on the axis even for a short record
            tmin = std::min(tmin, 1.0);
            tmax = std::max(tmax, 3.0);
        }
        const double x0 = std::floor(std::log10(tmin) * 4.0) / 4.0, x1 = std::ceil(std::log10(tmax) * 4.0) / 4.0;
        const double y0 = std::floor(std::log10(dmin) * 4.0) / 4.0 - 0.25,
                     y1 = std::ceil(std::log10(dmax) * 4.0) / 4.0 + 0.25;
        // The data area on the left two thirds; the legend beside it; the
        // title inside the canvas above the data area, left-aligned.
        plschr(0.0, 0.9);
        plvpor(0.08, 0.63, 0.13, 0.86);
        log_log_frame(x0, x1, y0, y1);
        pllab("averaging time #gt (s)", ("Allan deviation #gs(#gt) (" + plot_unit(panel.unit) + ")").c_str(), "");
        plschr(0.0, 1.0);
        plmtex("t", 1.6, 0.0, 0.0, (panel.sensor + (pi == 0 && !p.title.empty() ? ": " + p.title : "")).c_str());
        plschr(0.0, 0.9);
        for (const ImuPlotAxis &a : panel.axes)
            band(log10_of(a.tau), log10_of(a.lo), log10_of(a.hi), axis_pale(a.axis));
        const double r = 0.012 * (x1 - x0), ry = 0.012 * (y1 - y0) * 2.0;
        for (const ImuPlotAxis &a : panel.axes) {
            const int colour = axis_strong(a.axis);
            line(log10_of(a.tau), log10_of(a.dev), colour, 1, 2.0);
            if (std::any_of(a.model.begin(), a.model.end(), [](double v) { return v > 0.0; }))
                line(log10_of(a.tau), log10_of(a.model), colour, kDashed, 1.6);
            std::vector<double> st, sd; // the closed-loop simulation where it has a value
            for (std::size_t i = 0; i < a.simulated.size() && i < a.tau.size(); ++i)
                if (a.simulated[i] > 0.0) {
                    st.push_back(a.tau[i]);
                    sd.push_back(a.simulated[i]);
                }
            if (st.size() >= 2)
                line(log10_of(st), log10_of(sd), colour, kDotted, 2.2);
        }
        // Where the terms are read (IEEE 952): N on its asymptote at 1 s, K
        // on its asymptote at 3 s (an open square: an upper bound).
        for (const ImuPlotAxis &a : panel.axes) {
            if (a.n > 0.0)
                marker_at(0.0, std::log10(a.n), r, ry, 'd', axis_strong(a.axis));
            if (a.k > 0.0)
                marker_at(std::log10(3.0), std::log10(a.k), r, ry, a.k_resolved ? 's' : 'o', axis_strong(a.axis));
        }
        // The legend: one line per axis with its two values, then the styles once.
        std::vector<LegendRow> rows;
        rows.push_back({"N (" + plot_unit(panel.n_unit) + "),  K (" + plot_unit(panel.k_unit) + ")"});
        static const char *const kAxisName[] = {"x", "y", "z"};
        for (const ImuPlotAxis &a : panel.axes) {
            const std::string which = a.axis >= 0 && a.axis < 3 ? std::string(kAxisName[a.axis]) + "  " : "";
            rows.push_back({which + a.name + ":  N " + (a.n_resolved ? "" : "< ") + short_number(a.n) + ",  K " +
                                (a.k_resolved ? "" : "< ") + short_number(a.k),
                            axis_strong(a.axis), 1, axis_pale(a.axis)});
        }
        rows.push_back({"measured, 68 % band", kInk, 1, kGrey});
        rows.push_back({"fitted model", kInk, kDashed});
        rows.push_back({"closed-loop simulation", kInk, kDotted});
        rows.push_back({"N, read at #gt = 1 s", kInk, kTextOnly, -1, 'd'});
        rows.push_back({"K, read at #gt = 3 s (open: bound)", kInk, kTextOnly, -1, 's'});
        plschr(0.0, 0.78);
        const double height = 0.06 * static_cast<double>(rows.size()) + 0.03;
        hand_legend(rows, 0.655, 0.99, std::max(0.13, 0.86 - height), 0.86);
        plschr(0.0, 0.9);
    }
    page.finish();
}

namespace {

// Bins across the data area: about two per pixel column of the 1200 px page.
constexpr std::size_t kEnvelopeBins = 2000;

// A long series decimated for drawing with its extremes kept: per bin (equal
// index ranges) the minimum and the maximum in the order they occur, so the
// polyline reaches every peak a full-resolution plot would show. Series up to
// twice the bin count are returned whole.
void envelope(const std::vector<double> &t, const std::vector<double> &y, std::vector<double> &tx, std::vector<double> &yx)
{
    tx.clear();
    yx.clear();
    const std::size_t n = t.size();
    if (n <= 2 * kEnvelopeBins) {
        tx = t;
        yx = y;
        return;
    }
    for (std::size_t b = 0; b < kEnvelopeBins; ++b) {
        const std::size_t lo = b * n / kEnvelopeBins, hi = (b + 1) * n / kEnvelopeBins;
        std::size_t imin = lo, imax = lo;
        for (std::size_t i = lo; i < hi; ++i) {
            if (y[i] < y[imin])
                imin = i;
            if (y[i] > y[imax])
                imax = i;
        }
        for (std::size_t i : {std::min(imin, imax), std::max(imin, imax)}) {
            tx.push_back(t[i]);
            yx.push_back(y[i]);
        }
    }
}

// The band's outline thinned the same way: per bin the lowest lower and the
// highest upper bound, at the bin's middle time.
void band_envelope(const std::vector<double> &t, const std::vector<double> &lo, const std::vector<double> &hi,
                   std::vector<double> &tx, std::vector<double> &lox, std::vector<double> &hix)
{
    const std::size_t n = t.size();
    if (n <= 2 * kEnvelopeBins) {
        tx = t;
        lox = lo;
        hix = hi;
        return;
    }
    tx.clear();
    lox.clear();
    hix.clear();
    for (std::size_t b = 0; b < kEnvelopeBins; ++b) {
        const std::size_t a = b * n / kEnvelopeBins, e = (b + 1) * n / kEnvelopeBins;
        double l = INFINITY, h = -INFINITY;
        for (std::size_t i = a; i < e; ++i) {
            if (std::isfinite(lo[i]))
                l = std::min(l, lo[i]);
            if (std::isfinite(hi[i]))
                h = std::max(h, hi[i]);
        }
        tx.push_back(t[(a + e) / 2]);
        lox.push_back(std::isfinite(l) ? l : NAN);
        hix.push_back(std::isfinite(h) ? h : NAN);
    }
}

// A time axis in the unit that reads best: s, min or h.
double time_unit(double span_s, std::string &label)
{
    if (span_s >= 2.0 * 3600.0) {
        label = "time (h)";
        return 1.0 / 3600.0;
    }
    if (span_s >= 10.0 * 60.0) {
        label = "time (min)";
        return 1.0 / 60.0;
    }
    label = "time (s)";
    return 1.0;
}

} // namespace

void write_filter_plot(const std::string &file, const FilterPlot &p)
{
    if (p.axes.empty() || p.axes.front().t.size() < 2)
        throw CommandError{1, "--plot: nothing to plot (fewer than two samples)"};
    Page page(file, 1, static_cast<int>(p.axes.size()), 1200, 420 + 330 * static_cast<int>(p.axes.size() - 1));
    for (std::size_t ai = 0; ai < p.axes.size(); ++ai) {
        const FilterSeries &a = p.axes[ai];
        std::string t_label;
        const double t_scale = time_unit(a.t.back() - a.t.front(), t_label);
        std::vector<double> t(a.t.size()), lo(a.t.size()), hi(a.t.size());
        double ymin = INFINITY, ymax = -INFINITY;
        for (std::size_t i = 0; i < a.t.size(); ++i) {
            t[i] = a.t[i] * t_scale;
            lo[i] = a.estimate[i] - 2.0 * a.sd[i];
            hi[i] = a.estimate[i] + 2.0 * a.sd[i];
            for (double v : {a.y[i], lo[i], hi[i]})
                if (std::isfinite(v)) {
                    ymin = std::min(ymin, v);
                    ymax = std::max(ymax, v);
                }
        }
        // Drawn thinned (min/max per bin): a million samples plot in well
        // under a second and show their envelope, not a solid block.
        std::vector<double> ty, yy, te, ye, tb, lob, hib;
        envelope(t, a.y, ty, yy);
        envelope(t, a.estimate, te, ye);
        band_envelope(t, lo, hi, tb, lob, hib);
        const double pad = 0.08 * (ymax - ymin > 0 ? ymax - ymin : 1.0);
        pladv(0);
        plvpor(0.08, 0.78, 0.18, 0.86);
        plwind(t.front(), t.back(), ymin - pad, ymax + pad);
        plcol0(kGrey);
        plbox("g", 0.0, 0, "g", 0.0, 0);
        plcol0(kInk);
        plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
        const bool thinned = a.t.size() > 2 * kEnvelopeBins;
        pllab(t_label.c_str(), (a.label + " (" + p.unit + ")").c_str(),
              ai == 0 ? (p.title + (thinned ? " (min/max per pixel column)" : "")).c_str() : "");
        line(ty, yy, kGrey, 1, 0.6);
        band(tb, lob, hib, pale(0));
        line(te, ye, strong(0), 1, 1.6);
        legend({{"measurement", kGrey, 1}, {p.method + " estimate", strong(0), 1}, {"+-2#gs band", pale(0), 0}},
               PL_POSITION_RIGHT | PL_POSITION_OUTSIDE);
    }
    page.finish();
}

void write_identify_plot(const std::string &file, const std::string &source, const std::vector<IdentifyPlot> &axes)
{
    if (axes.empty())
        return;
    Page page(file, 2, static_cast<int>(axes.size()), 1200, 480 + 380 * static_cast<int>(axes.size() - 1));
    for (const auto &a : axes) {
        // Sample autocorrelation of the residuals at lags 1..L.
        const std::size_t n = a.residuals.size();
        const int L = std::max(20, std::min(a.lb_lags, 200));
        double mean = 0.0, c0 = 0.0;
        for (double r : a.residuals)
            mean += r;
        mean /= static_cast<double>(std::max<std::size_t>(n, 1));
        for (double r : a.residuals)
            c0 += (r - mean) * (r - mean);
        std::vector<double> lag, acf;
        double amax = 0.0;
        for (int h = 1; h <= L && static_cast<std::size_t>(h) < n; ++h) {
            double ch = 0.0;
            for (std::size_t t = static_cast<std::size_t>(h); t < n; ++t)
                ch += (a.residuals[t] - mean) * (a.residuals[t - static_cast<std::size_t>(h)] - mean);
            lag.push_back(h);
            acf.push_back(c0 > 0 ? ch / c0 : 0.0);
            amax = std::max(amax, std::abs(acf.back()));
        }
        const double bound = 1.96 / std::sqrt(static_cast<double>(std::max<std::size_t>(n, 1)));
        const double ylim = std::max(1.3 * std::max(amax, bound), 0.05);
        plcol0(kInk);
        plsyax(6, 0); // plain decimals (0.02): no "x10^-2" over the title
        plenv(0.0, L + 1.0, -ylim, 1.35 * ylim, 0, 0);
        plsyax(0, 0);
        char title[160];
        std::snprintf(title, sizeof title, "%s: residual ACF, Ljung-Box Q(%d) p = %.3g", a.column.c_str(), a.lb_lags,
                      a.lb_p);
        pllab("lag (samples)", "autocorrelation", title);
        for (std::size_t i = 0; i < lag.size(); ++i) {
            const double x[2] = {lag[i], lag[i]}, y[2] = {0.0, acf[i]};
            plcol0(std::abs(acf[i]) > bound ? strong(1) : strong(0));
            plwidth(3.0);
            plline(2, x, y);
        }
        plwidth(1.0);
        line({0.0, L + 1.0}, {bound, bound}, strong(1), 2, 1.0);
        line({0.0, L + 1.0}, {-bound, -bound}, strong(1), 2, 1.0);
        legend({{"ACF of the residuals", strong(0), 1},
                {"outside the bounds", strong(1), 1},
                {"+-1.96/sqrt(n) (white noise, 95 %)", strong(1), 2}},
               PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE);

        // Characteristic roots (eigenvalues of the companion matrix) and the unit circle.
        plcol0(kInk);
        plenv(-1.5, 1.5, -1.3, 1.75, 1, 2);
        std::snprintf(title, sizeof title, "%s: AR(%d) characteristic roots", a.column.c_str(), a.order);
        pllab("real part", "imaginary part", title);
        std::vector<double> cx, cy;
        for (int s = 0; s <= 180; ++s) {
            cx.push_back(std::cos(2.0 * M_PI * s / 180.0));
            cy.push_back(std::sin(2.0 * M_PI * s / 180.0));
        }
        line(cx, cy, kGrey, 1, 1.2);
        // Each root as a ring centred exactly on it (a font glyph sits off its
        // point, so a real root looked complex).
        for (std::size_t i = 0; i < a.roots_real.size(); ++i) {
            std::vector<double> rx, ry;
            for (int s = 0; s <= 36; ++s) {
                rx.push_back(a.roots_real[i] + 0.05 * std::cos(2.0 * M_PI * s / 36.0));
                ry.push_back(a.roots_imag[i] + 0.05 * std::sin(2.0 * M_PI * s / 36.0));
            }
            line(rx, ry, strong(0), 1, 2.0);
        }
        legend({{"roots (inside the circle: stationary)", strong(0), 1}, {"unit circle", kGrey, 1}},
               PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE);
    }
    (void)source;
    page.finish();
}

void write_lot_plot(const std::string &file, const LotPlot &p)
{
    if (p.panels.empty())
        throw CommandError{1, "--plot: nothing to plot (no unit was characterised)"};
    Page page(file, 1, static_cast<int>(p.panels.size()), 1400, 700 * static_cast<int>(p.panels.size()));
    for (const LotPanel &panel : p.panels) {
        double tmin = INFINITY, tmax = 0.0, dmin = INFINITY, dmax = 0.0;
        for (const LotCurve &c : panel.curves)
            for (std::size_t i = 0; i < c.tau.size() && i < c.dev.size(); ++i)
                if (c.tau[i] > 0.0 && c.dev[i] > 0.0 && std::isfinite(c.dev[i])) {
                    tmin = std::min(tmin, c.tau[i]);
                    tmax = std::max(tmax, c.tau[i]);
                    dmin = std::min(dmin, c.dev[i]);
                    dmax = std::max(dmax, c.dev[i]);
                }
        pladv(0);
        if (!(tmax > tmin) || !(dmax > dmin))
            continue;
        std::size_t outliers = 0;
        for (const LotCurve &c : panel.curves)
            outliers += c.outlier;
        // Room at the right for the outliers' names at their curves' ends.
        const double x0 = std::floor(std::log10(tmin) * 4.0) / 4.0,
                     x1 = std::ceil(std::log10(tmax) * 4.0) / 4.0 + (outliers ? 0.5 + 0.03 * (std::log10(tmax) - x0) : 0.0);
        const double y0 = std::floor(std::log10(dmin) * 4.0) / 4.0 - 0.25, y1 = std::ceil(std::log10(dmax) * 4.0) / 4.0 + 0.25;
        plvpor(0.1, 0.74, 0.16, 0.9);
        log_log_frame(x0, x1, y0, y1);
        pllab("averaging time #gt (s)", ("oadev #gs(#gt) (" + panel.unit + ")").c_str(),
              (p.title + ", " + panel.sensor + " (" + std::to_string(panel.curves.size()) + " axes, " +
               std::to_string(outliers) + " outliers)")
                  .c_str());
        // The good axes thin and pale under the outliers, so a lot of
        // hundreds reads as a band with the odd ones standing out.
        for (int pass = 0; pass < 2; ++pass)
            for (const LotCurve &c : panel.curves)
                if (c.outlier == (pass == 1))
                    line(log10_of(c.tau), log10_of(c.dev), c.outlier ? strong(1) : pale(0), 1, c.outlier ? 1.6 : 0.6);
        // Each outlier named at its curve's last point; names that would
        // overlap are moved apart vertically, in the order of their ends.
        std::vector<std::pair<double, const LotCurve *>> ends; // (log10 dev at the end, curve)
        std::vector<double> end_x;
        for (const LotCurve &c : panel.curves) {
            if (!c.outlier)
                continue;
            for (std::size_t i = std::min(c.tau.size(), c.dev.size()); i-- > 0;)
                if (c.tau[i] > 0.0 && c.dev[i] > 0.0 && std::isfinite(c.dev[i])) {
                    ends.push_back({std::log10(c.dev[i]), &c});
                    break;
                }
        }
        std::sort(ends.begin(), ends.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
        const double gap = 0.032 * (y1 - y0);
        std::vector<double> label_y;
        for (std::size_t i = 0; i < ends.size(); ++i)
            label_y.push_back(i == 0 ? ends[i].first : std::max(ends[i].first, label_y.back() + gap));
        if (!label_y.empty() && label_y.back() > y1 - gap) { // pushed off the top: shift the column down
            const double shift = label_y.back() - (y1 - gap);
            for (double &y : label_y)
                y -= shift;
        }
        plschr(0.0, 0.6);
        for (std::size_t i = 0; i < ends.size(); ++i) {
            const LotCurve &c = *ends[i].second;
            std::size_t last = std::min(c.tau.size(), c.dev.size());
            while (last > 0 && !(c.dev[last - 1] > 0.0 && std::isfinite(c.dev[last - 1])))
                --last;
            const double lx = std::log10(c.tau[last - 1]);
            plcol0(strong(1));
            line({lx, lx + 0.08}, {ends[i].first, label_y[i]}, strong(1), 1, 0.6);
            plptex(lx + 0.1, label_y[i] - 0.01 * (y1 - y0), 1.0, 0.0, 0.0, c.label.c_str());
        }
        plschr(0.0, 0.85);
        // The lot's median curve, at each tau the curves share.
        std::vector<double> mt, md;
        for (std::size_t i = 0;; ++i) {
            std::vector<double> at;
            double tau = NAN;
            for (const LotCurve &c : panel.curves)
                if (i < c.tau.size() && i < c.dev.size() && std::isfinite(c.dev[i]) &&
                    (std::isnan(tau) || std::abs(c.tau[i] - tau) <= 1e-9 * tau)) {
                    tau = c.tau[i];
                    at.push_back(c.dev[i]);
                }
            if (at.size() * 2 < panel.curves.size())
                break;
            std::sort(at.begin(), at.end());
            mt.push_back(tau);
            md.push_back(at.size() % 2 ? at[at.size() / 2] : 0.5 * (at[at.size() / 2 - 1] + at[at.size() / 2]));
        }
        line(log10_of(mt), log10_of(md), kInk, 1, 2.2);
        std::vector<LegendEntry> entries{{"units within the lot", pale(0), 1},
                                         {"outliers of the lot", strong(1), 1},
                                         {"lot median", kInk, 1}};
        // Each maximum as the asymptote it bounds (IEEE 952): N/sqrt(tau),
        // the bias instability's floor 0.664 B, K sqrt(tau/3).
        int style = 2;
        for (const auto &[term, max] : panel.limits) {
            const int k = term == "noise_density" ? 1 : term == "bias_instability" ? 2 : 3;
            std::vector<double> x, y;
            for (int s = 0; s <= 60; ++s) {
                const double lx = x0 + (x1 - x0) * s / 60.0;
                x.push_back(lx);
                y.push_back(std::log10(asymptote(k, max, std::pow(10.0, lx))));
            }
            line(x, y, kInk, style, 1.2);
            entries.push_back({"limit: " + term, kInk, style});
            style = style == 2 ? 3 : style + 2;
        }
        legend(entries, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE);
    }
    page.finish();
}

#endif

} // namespace gyrf_tool
