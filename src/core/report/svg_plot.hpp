// Log-log Allan plots as SVG text, for the HTML reports (report/*.cpp): the
// library draws its own, so a C program and Python write the same page as
// the gyrf tool, with no plotting library behind the ABI. Text is SVG
// <text> in the reader's sans-serif font (no embedded or fetched fonts).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace gyrf::core::report {

enum class LineStyle { solid, dashed, dotted };

struct SvgSeries {
    std::vector<double> x, y;    // > 0 to be drawn (others break the line)
    std::string colour;          // CSS colour, "#d22828"
    LineStyle style = LineStyle::solid;
    double width = 1.5;          // px
    std::string end_label;       // written at the last drawn point ("" none)
    std::string tooltip;         // <title> of the line ("" none)
};

struct SvgBand {
    std::vector<double> x, lo, hi; // a filled area between lo and hi
    std::string colour;            // its fill (drawn with 0.28 opacity)
};

struct SvgMarker {
    double x = 0.0, y = 0.0;
    char shape = 'd';   // 'd' diamond, 's' square, 'o' open square
    std::string colour;
    std::string tooltip;
};

struct SvgLegendRow {
    std::string text;
    std::string colour;      // "" text alone
    LineStyle style = LineStyle::solid;
    std::string band;        // a band's colour behind the sample ("" none)
    char marker = 0;         // a marker instead of the line
    SvgLegendRow(std::string text_, std::string colour_ = "", LineStyle style_ = LineStyle::solid,
                 std::string band_ = "", char marker_ = 0)
        : text(std::move(text_)), colour(std::move(colour_)), style(style_), band(std::move(band_)), marker(marker_)
    {
    }
};

struct SvgPlot {
    std::string id; // unique in the page: names the plot's clip path
    std::string title, x_label, y_label;
    int width = 980, height = 440; // px; the legend takes the right 300 px when there is one
    std::vector<SvgBand> bands;
    std::vector<SvgSeries> series;
    std::vector<SvgMarker> markers;
    std::vector<SvgLegendRow> legend;
    bool extend_to_1_and_3_s = false; // the tau axis reaches 1 s and 3 s (where N and K are read)
};

// The plot as an <svg> element (no XML prolog: it is inlined in HTML), with
// role="img" and the title as its accessible name. Decade ticks labelled
// 10^k, grid at 1..9 x 10^k. A plot with nothing to draw says so.
std::string render_svg(const SvgPlot &plot);

// The colour of sensor axis a (0, 1, 2: x, y, z in red, green, blue; other
// values: further colours), strong for lines and pale for bands.
const char *axis_colour(int a);
const char *axis_band_colour(int a);

} // namespace gyrf::core::report
