// Plots of the gyrf tool, drawn with PLplot's cairo devices; the format comes
// from the file name (.png, .svg, .pdf). Built only when PLplot is found
// (Meson feature `plots`); otherwise every write_* throws a CommandError
// saying so. The library never depends on PLplot.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace gyrf_tool {

// One Allan curve with its confidence band and fitted IEEE 952 terms.
struct AllanCurve {
    std::string label;                        // axis name
    std::vector<double> tau, dev, lo, hi;     // s, unit/s
    std::vector<double> model;                // the fitted noise model at each tau (empty: none)
    std::vector<double> simulated;            // a record simulated from the fitted terms (gyrf imu; empty: none)
    std::array<double, 5> terms{};            // Q, N, B, K, R in base units (0 = absent)
    std::array<std::string, 5> term_labels{}; // e.g. "N = 0.0812 deg/sqrt(h)"
    double floor_tau = 0.0, floor_dev = 0.0;  // the datasheet floor (0: none)
};

struct AllanPlot {
    std::string title, stat, unit; // unit of the deviation, e.g. "deg/s"
    std::string ci_label = "68 %"; // the bands' confidence level
    std::vector<AllanCurve> curves;
};

// gyrf imu: one panel per sensor, each in its own unit; x, y, z in red,
// green, blue; measured solid with its 68 % band, fitted model dashed,
// closed-loop simulation dotted; N marked at tau = 1 s and K at tau = 3 s
// (where IEEE 952 reads them), their values in the legend.
struct ImuPlotAxis {
    std::string name;                                    // the channel, e.g. "gx_dps"
    int axis = -1;                                       // 0, 1, 2: x, y, z (gyrf_imu_axis_index); -1 unknown
    std::vector<double> tau, dev, lo, hi, model, simulated; // s, SI
    double n = 0.0, k = 0.0;                             // N, K (SI); K may be an upper bound
    bool n_resolved = false, k_resolved = false;
};

struct ImuPlotPanel {
    std::string sensor, unit, n_unit, k_unit; // "gyroscope", "rad/s", "rad/s/sqrt(Hz)", "rad/s^2/sqrt(Hz)"
    std::vector<ImuPlotAxis> axes;
};

struct ImuPlot {
    std::string title; // names the recording; drawn inside the canvas
    std::vector<ImuPlotPanel> panels;
};

// Measurement, estimate and its +-2 sigma band over time, one panel per axis.
struct FilterSeries {
    std::string label;
    std::vector<double> t, y, estimate, sd;
};

struct FilterPlot {
    std::string title, method, unit;
    std::vector<FilterSeries> axes;
};

// Residual autocorrelation with the white-noise bounds, and the roots.
struct IdentifyPlot {
    std::string column;
    std::vector<double> residuals, roots_real, roots_imag;
    int lb_lags = 0, order = 0;
    double lb_p = 0.0;
};

// A lot of units (gyrf batch): every unit's Allan curve over each other, one
// panel per sensor, outliers drawn apart, each limit's asymptote dashed.
struct LotCurve {
    std::string label;             // "unit axis"
    std::vector<double> tau, dev;  // s, SI unit
    bool outlier = false;
};

struct LotPanel {
    std::string sensor, unit;                             // "gyroscope", "rad/s"
    std::vector<LotCurve> curves;
    std::vector<std::pair<std::string, double>> limits;   // term name, maximum (SI)
};

struct LotPlot {
    std::string title;
    std::vector<LotPanel> panels;
};

// True when the tool was built with PLplot.
bool plots_available();

// Checks a --plot target before any work is done: a known extension and a
// build with PLplot (CommandError otherwise). "" (no plot) passes.
void check_plot_target(const std::string &file);

void write_allan_plot(const std::string &file, const AllanPlot &plot);
void write_imu_plot(const std::string &file, const ImuPlot &plot);
void write_filter_plot(const std::string &file, const FilterPlot &plot);
void write_identify_plot(const std::string &file, const std::string &source, const std::vector<IdentifyPlot> &axes);
void write_lot_plot(const std::string &file, const LotPlot &plot);

} // namespace gyrf_tool
