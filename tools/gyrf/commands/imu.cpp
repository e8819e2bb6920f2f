// gyrf imu: from a static recording to the noise parameters of an estimator
// (every format of the library's table: Kalibr, OpenVINS, VINS, MATLAB,
// ORB-SLAM3, Basalt, JSON), each with its interval, a verdict on the
// record's length, warnings from the time stamps, and a closed-loop check of
// the fitted terms. The characterisation and the files are the library's
// (gyrf-imu.h); this command reads the recording, prints the table and
// writes the files as one set. Conventions: docs/imu-params.md.
#include "commands.hpp"

#include "bag_input.hpp"
#include "choices.hpp"
#include "common.hpp"
#include "file_set.hpp"
#include "imu_characterisation.hpp"
#include "input.hpp"
#include "plot.hpp"
#include "progress.hpp"

#include <gyrf/gyrf.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace gyrf_tool {

namespace {

struct ImuOptions {
    InputOptions in;
    std::string format = "all";
    std::string choose = "worst";
    std::string out = ".";
    std::string plot, report;
    double inflate = 1.0;
    std::uint64_t seed = 1;
    bool json = false, quiet = false;
};

std::string sci(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%.6e", v);
    return b;
}

std::string bag_topic(const ImuOptions &o)
{
    if (!o.in.topic.empty())
        return o.in.topic;
    size_t count = 0;
    if (gyrf_bag_topics(o.in.file.c_str(), nullptr, 0, &count, nullptr) != GYRF_OK || count == 0)
        return "";
    std::vector<gyrf_bag_topic> topics(count);
    for (gyrf_bag_topic &t : topics)
        t.struct_size = sizeof t;
    if (gyrf_bag_topics(o.in.file.c_str(), topics.data(), topics.size(), &count, nullptr) != GYRF_OK)
        return "";
    std::string found;
    for (std::size_t i = 0; i < count; ++i)
        if (topics[i].holds_imu) {
            if (!found.empty())
                return ""; // several: the reader would have refused without --topic
            found = topics[i].name;
        }
    return found;
}

void print_table(const ImuCharacterisation &c, const std::vector<AxisView> &axes, const ImuOptions &o,
                 const std::string &file, std::size_t samples, double rate)
{
    std::printf("gyrf imu: %s, %zu samples at %.6g Hz (%.2f h)\n", file.c_str(), samples, rate,
                static_cast<double>(samples) / rate / 3600.0);
    std::printf("%-10s %-26s %-26s %-22s %-18s %s\n", "axis", "noise density (68 %)", "random walk (68 %)",
                "bias instability", "closed loop", "record");
    auto est = [](const gyrf_imu_estimate &e) {
        if (!e.resolved)
            return "< " + fmt(e.upper, "%.3g") + " (unresolved)";
        return fmt(e.value, "%.4g") + " +- " + fmt(e.sigma, "%.2g");
    };
    auto rows = [&](bool accelerometer, const char *nu, const char *ku, const char *bu) {
        bool any = false;
        for (const AxisView &v : axes)
            any = any || (v.a.accelerometer != 0) == accelerometer;
        if (!any)
            return;
        std::printf("  units: %s, %s, %s\n", nu, ku, bu);
        for (const AxisView &v : axes) {
            const gyrf_imu_axis &a = v.a;
            if ((a.accelerometer != 0) != accelerometer)
                continue;
            const double h = a.hours_for_random_walk_20pct;
            const bool lower = a.hours_is_lower_bound != 0;
            std::string rec = !lower && !std::isfinite(h) ? "long enough"
                              : std::isfinite(h)          ? (lower ? "> " : "") + fmt(h, "%.3g") + " h for K +-20 %"
                              : std::isnan(h)             ? "longer (K unresolved)"
                                                          : "K out of reach";
            const bool bi = a.bias_instability_resolved != 0;
            std::printf("%-10s %-26s %-26s %-22s %-18s %s\n", a.name, est(a.noise_density).c_str(),
                        est(a.random_walk).c_str(),
                        ((bi ? "" : "< ") + fmt(a.bias_instability, "%.3g") +
                         (bi ? " @ " + fmt(a.bias_instability_tau, "%.3g") + " s" : ""))
                            .c_str(),
                        (fmt(100.0 * a.loop_median_rel_error, "%.1f") + " % (" + fmt(a.loop_worst_ratio, "%.2f") + "x)")
                            .c_str(),
                        rec.c_str());
        }
    };
    rows(false, "rad/s/sqrt(Hz)", "rad/s^2/sqrt(Hz)", "rad/s");
    rows(true, "m/s^2/sqrt(Hz)", "m/s^3/sqrt(Hz)", "m/s^2");
    bool has_accel = false;
    for (const AxisView &v : axes)
        has_accel = has_accel || v.a.accelerometer;
    const gyrf_imu_choice how = o.choose == "worst" ? GYRF_IMU_WORST : GYRF_IMU_MEAN;
    auto line = [&](const char *key, gyrf_imu_sensor sensor, gyrf_imu_term term, const char *unit) {
        const gyrf_imu_value v = c.chosen(sensor, term, how);
        std::printf("%-28s %s %s  (%s%s)\n", key, sci(v.value * o.inflate).c_str(), unit, v.from,
                    v.resolved ? "" : ", upper bound");
    };
    auto worst_mean = [&](const char *what, gyrf_imu_sensor sensor, gyrf_imu_term term, const char *unit) {
        if (sensor == GYRF_IMU_ACCELEROMETER && !has_accel)
            return;
        const gyrf_imu_value w = c.chosen(sensor, term, GYRF_IMU_WORST), m = c.chosen(sensor, term, GYRF_IMU_MEAN);
        std::printf("  %-26s worst %s (%s), mean %s %s\n", what, sci(w.value).c_str(), w.from, sci(m.value).c_str(),
                    unit);
    };
    worst_mean("gyro noise density", GYRF_IMU_GYROSCOPE, GYRF_IMU_NOISE_DENSITY, "rad/s/sqrt(Hz)");
    worst_mean("gyro random walk", GYRF_IMU_GYROSCOPE, GYRF_IMU_RANDOM_WALK, "rad/s^2/sqrt(Hz)");
    worst_mean("accel noise density", GYRF_IMU_ACCELEROMETER, GYRF_IMU_NOISE_DENSITY, "m/s^2/sqrt(Hz)");
    worst_mean("accel random walk", GYRF_IMU_ACCELEROMETER, GYRF_IMU_RANDOM_WALK, "m/s^3/sqrt(Hz)");
    std::printf("written (--choose %s%s):\n", o.choose.c_str(),
                o.inflate != 1.0 ? (", --inflate " + fmt(o.inflate, "%g")).c_str() : "");
    line("gyroscope_noise_density", GYRF_IMU_GYROSCOPE, GYRF_IMU_NOISE_DENSITY, "rad/s/sqrt(Hz)");
    line("gyroscope_random_walk", GYRF_IMU_GYROSCOPE, GYRF_IMU_RANDOM_WALK, "rad/s^2/sqrt(Hz)");
    if (has_accel) {
        line("accelerometer_noise_density", GYRF_IMU_ACCELEROMETER, GYRF_IMU_NOISE_DENSITY, "m/s^2/sqrt(Hz)");
        line("accelerometer_random_walk", GYRF_IMU_ACCELEROMETER, GYRF_IMU_RANDOM_WALK, "m/s^3/sqrt(Hz)");
    }
}

// The recording's name for a title: its base name, a long one shortened in the middle.
std::string title_name(const std::string &file)
{
    std::string base = file.substr(file.find_last_of('/') + 1);
    if (base.size() > 60)
        base = base.substr(0, 28) + "..." + base.substr(base.size() - 28);
    return base;
}

void write_plot(const std::string &path, const std::string &file, const std::vector<AxisView> &axes, double rate)
{
    ImuPlot plot;
    char hz[32];
    std::snprintf(hz, sizeof hz, "%.6g Hz", rate);
    plot.title = title_name(file) + " at " + hz;
    for (bool accelerometer : {false, true}) {
        ImuPlotPanel panel;
        panel.sensor = accelerometer ? "accelerometer" : "gyroscope";
        panel.unit = accelerometer ? "m/s^2" : "rad/s";
        panel.n_unit = accelerometer ? "m/s^2/sqrt(Hz)" : "rad/s/sqrt(Hz)";
        panel.k_unit = accelerometer ? "m/s^3/sqrt(Hz)" : "rad/s^2/sqrt(Hz)";
        const gyrf_imu_sensor sensor = accelerometer ? GYRF_IMU_ACCELEROMETER : GYRF_IMU_GYROSCOPE;
        for (const AxisView &v : axes) {
            if ((v.a.accelerometer != 0) != accelerometer)
                continue;
            ImuPlotAxis a;
            a.name = v.a.name;
            a.axis = gyrf_imu_axis_index(v.a.name, sensor);
            a.tau = v.tau;
            a.dev = v.dev;
            a.lo = v.lo;
            a.hi = v.hi;
            a.model = v.model;
            a.simulated = v.simulated;
            a.n_resolved = v.a.noise_density.resolved != 0;
            a.n = a.n_resolved ? v.a.noise_density.value : v.a.noise_density.upper;
            a.k_resolved = v.a.random_walk.resolved != 0;
            a.k = a.k_resolved ? v.a.random_walk.value : v.a.random_walk.upper;
            panel.axes.push_back(std::move(a));
        }
        // Colours by sensor axis when every channel names a different one,
        // else by order (a recording of two x channels keeps two colours).
        std::vector<int> seen(3, 0);
        bool distinct = true;
        for (const ImuPlotAxis &a : panel.axes)
            distinct = distinct && a.axis >= 0 && seen[static_cast<std::size_t>(a.axis)]++ == 0;
        if (!distinct)
            for (std::size_t i = 0; i < panel.axes.size(); ++i)
                panel.axes[i].axis = static_cast<int>(i);
        if (!panel.axes.empty())
            plot.panels.push_back(std::move(panel));
    }
    write_imu_plot(path, plot);
}

int run_imu(const ImuOptions &o)
{
    check_plot_target(o.plot);
    check_report_target(o.report);
    if (!(o.inflate >= 1.0) || !std::isfinite(o.inflate))
        throw CommandError{2, "--inflate must be a finite factor >= 1"};
    if (o.format != "json" || !o.json) {
        // A folder that does not exist yet is made (with its parents), as
        // gyrf demo --out does; a path that is something else is refused
        // before any work.
        std::error_code ec;
        std::filesystem::create_directories(o.out, ec);
        struct stat st{};
        if (::stat(o.out.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
            throw CommandError{2, "--out " + o.out + ": not a directory" +
                                      (ec ? " (cannot create it: " + ec.message() + ")" : std::string())};
    }
    const bool bag = is_bag_path(o.in.file);
    InputOptions in = o.in;
    if (bag && in.column.empty() && in.accel_column.empty()) {
        in.column = "gyro_x,gyro_y,gyro_z";
        in.accel_column = "accel_x,accel_y,accel_z";
    }
    std::unique_ptr<BusyIndicator> busy(new BusyIndicator("imu: reading " + o.in.file, o.quiet));
    Recording rec;
    try {
        rec = read_input(in, parse_scale(in.scale));
    } catch (const InputError &e) {
        // A bag type without an accelerometer: the gyro axes alone.
        if (!(bag && o.in.accel_column.empty() && std::string(e.what()).find("no accelerometer") != std::string::npos))
            throw;
        in.accel_column.clear();
        rec = read_input(in, parse_scale(in.scale));
    }
    busy.reset();
    // The stamps' rate is the data's: --rate, with stamps, is the sensor's rate to compare with.
    const double rate = rec.time_rate_hz ? *rec.time_rate_hz : resolve_rate(o.in.rate, rec);
    report_gaps(rec, true);
    ImuCharacterisation::Settings settings;
    settings.choice = o.choose == "worst" ? GYRF_IMU_WORST : GYRF_IMU_MEAN;
    settings.inflate = o.inflate;
    settings.seed = o.seed;
    ImuCharacterisation c(settings, rec, rate, o.in.rate, o.in.file, bag ? bag_topic(o) : "");
    bool any_gyro = false;
    for (const Series &series : rec.axes) {
        const std::string unit = axis_unit(series, o.in.units);
        if (unit != "deg/s" && unit != "rad/s" && unit != "m/s^2")
            throw CommandError{2, o.in.file + ": " + series.column +
                                      ": unit unknown: give --units deg/s or rad/s for the gyro columns (after --scale), "
                                      "--accel-column for the accelerometer ones"};
        any_gyro = any_gyro || unit != "m/s^2";
        BusyIndicator axis_busy("imu: " + series.column, o.quiet);
        c.add(series, unit);
    }
    if (!any_gyro)
        throw CommandError{2, o.in.file + ": no gyro axis (--column)"};
    for (const std::string &w : c.warnings())
        std::cerr << "gyrf: warning: " << w << "\n";

    // The parameter files as one set: all replaced, or (a write failing)
    // none, the earlier set left whole. With --format json --json the JSON
    // goes to stdout instead of its file.
    FileSet files;
    std::vector<std::string> written;
    for (int i = 0; gyrf_imu_format_name(i); ++i) {
        const std::string name = gyrf_imu_format_name(i);
        if ((o.format != "all" && o.format != name) || (name == "json" && o.format == "json" && o.json))
            continue;
        written.push_back(o.out + "/" + gyrf_imu_format_file_name(i));
        files.add(written.back(), c.write(name.c_str()));
    }
    const std::string json_text = o.json ? c.write("json") : "";
    files.commit();
    if (!o.quiet)
        for (const std::string &w : written)
            std::cerr << "gyrf: wrote " << w << "\n";
    const std::vector<AxisView> axes = c.axes();
    if (o.json)
        std::cout << json_text;
    else
        print_table(c, axes, o, o.in.file, rec.axes.front().values.size(), rate);
    if (!o.plot.empty())
        write_plot(o.plot, o.in.file, axes, rate);
    if (!o.report.empty()) {
        write_whole_file(o.report, c.report(""));
        if (!o.quiet)
            std::cerr << "gyrf: wrote " << o.report << "\n";
    }
    return 0;
}

} // namespace

void add_imu_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<ImuOptions>();
    CLI::App *cmd = app.add_subcommand(
        "imu", "IMU noise parameters for Kalibr, OpenVINS, VINS, MATLAB imuSensor, ORB-SLAM3, Basalt (all axes, "
               "intervals, closed-loop check)");
    add_input_options(cmd, o->in, "and, with --rate, checked against the sensor's rate", "for the SI conversion");
    std::vector<std::string> formats = family_names(gyrf_imu_format_name);
    std::string help;
    for (int i = 0; gyrf_imu_format_name(i); ++i)
        help += std::string(gyrf_imu_format_name(i)) + " (" + gyrf_imu_format_file_name(i) + "), ";
    formats.push_back("all");
    cmd->add_option("--format", o->format, help + "or all (default)")->check(CLI::IsMember(formats));
    cmd->add_option("--choose", o->choose, "Single-valued fields: worst (largest axis; default) or mean")
        ->check(CLI::IsMember({"worst", "mean"}));
    cmd->add_option("--inflate", o->inflate, "Multiply every written noise value by X >= 1 (recorded in the files)");
    cmd->add_option("--out", o->out, "Directory the files go to (default .)");
    cmd->add_option("--plot", o->plot, "Allan curves with the fitted model and the closed-loop simulation: FILE.png|.svg|.pdf");
    cmd->add_option("--report", o->report,
                    "A report page: FILE.html, self-contained (plots, terms, warnings, every parameter file)");
    add_seed_option(cmd, o->seed);
    cmd->add_flag("--json", o->json, "Print the JSON summary on stdout (with --format json, instead of writing the file)");
    cmd->add_flag("--quiet", o->quiet, "No progress indicator and no file list on stderr");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_imu(*o); }); });
}

} // namespace gyrf_tool
