// One unit of gyrf batch (batch_unit.hpp): its discovery through the
// library, its rows from the library's characterisation (gyrf-imu.h).
#include "batch_unit.hpp"

#include "imu_characterisation.hpp"
#include "bag_input.hpp"
#include "batch_lot.hpp"
#include "common.hpp"
#include "file_set.hpp"
#include "input.hpp"
#include "plot.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <climits>
#include <sys/file.h>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <poll.h>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace gyrf_tool::batch {

using nlohmann::json;

bool ends_with(const std::string &s, const std::string &tail)
{
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The units of the inputs (directories or list files), as the library finds
// them (gyrf_lot_units, gyrf-lot.h), the batch's own outputs left out.
std::vector<Unit> find_units(const std::vector<std::string> &inputs, const std::vector<std::string> &outputs,
                             bool quiet)
{
    gyrf_lot_units *raw = nullptr;
    if (gyrf_lot_units_create(&raw) != GYRF_OK)
        throw CommandError{1, "out of memory"};
    const std::unique_ptr<gyrf_lot_units, decltype(&gyrf_lot_units_destroy)> finder(raw, gyrf_lot_units_destroy);
    for (const std::string &p : outputs)
        gyrf_lot_units_exclude(finder.get(), p.c_str());
    for (const std::string &input : inputs)
        if (gyrf_lot_units_add(finder.get(), input.c_str(), 0) != GYRF_OK)
            throw CommandError{2, gyrf_lot_units_last_error(finder.get())};
    const char *notes = "";
    gyrf_lot_units_notes(finder.get(), &notes);
    if (!quiet && *notes) {
        std::istringstream lines(notes);
        for (std::string line; std::getline(lines, line);)
            std::cerr << "gyrf: warning: " << printable(line) << "\n";
    }
    std::size_t n = 0;
    gyrf_lot_units_count(finder.get(), &n);
    std::vector<Unit> units(n);
    for (std::size_t i = 0; i < n; ++i) {
        const char *path = "", *name = "";
        gyrf_lot_units_get(finder.get(), i, &path, &name);
        units[i] = {path, name};
    }
    return units;
}

// A fingerprint of what decides a unit's result besides its file: the
// library's version and every input option. A journal entry made with
// other options is not reused.
std::string fingerprint(const BatchOptions &o)
{
    const InputOptions &i = o.in;
    return std::string(gyrf_version_string()) + "|" + i.column + "|" + i.time_column + "|" + i.scale + "|" + i.units +
           "|" + i.topic + "|" + i.field + "|" + i.accel_column + "|" + i.accel_scale + "|" + shortest(i.rate);
}

json file_identity(const std::string &path)
{
    struct stat st{};
    if (::stat(path.c_str(), &st) != 0)
        return {{"size", nullptr}, {"mtime_ns", nullptr}};
    return {{"size", static_cast<long long>(st.st_size)},
            {"mtime_ns", static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec}};
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The rows of one unit (run in the child). Throws on failure.
json characterise(const Unit &u, const BatchOptions &o)
{
    InputOptions in = o.in;
    in.file = u.path;
    {
        // Before anything opens it: a FIFO would block the reader.
        struct stat st{};
        if (::stat(u.path.c_str(), &st) != 0)
            throw CommandError{2, u.path + ": " + std::strerror(errno)};
        if (!S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
            throw CommandError{2, u.path + ": " +
                                      (S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISSOCK(st.st_mode) ? "a socket" : "a device") +
                                      ", not a regular file"};
    }
    const bool bag = is_bag_path(u.path);
    if (bag) {
        // --column and --accel-column name a text recording's columns; a bag
        // always gives its gyro, and its accelerometer when its type has one.
        in.column = "gyro_x,gyro_y,gyro_z";
        in.accel_column = "accel_x,accel_y,accel_z";
        in.time_column.clear();
        in.scale = in.accel_scale = "1";
        in.units = "none";
    }
    // A text unit: the library's reader refuses an empty or binary file
    // and, as here, anything but a regular file.
    in.regular_file_only = true;
    Recording rec;
    try {
        rec = read_input(in, parse_scale(in.scale));
    } catch (const InputError &e) {
        // A bag type without an accelerometer: the gyro axes alone.
        if (!(bag && std::string(e.what()).find("no accelerometer") != std::string::npos))
            throw;
        in.accel_column.clear();
        rec = read_input(in, parse_scale(in.scale));
    }
    const double rate = rec.time_rate_hz ? *rec.time_rate_hz : resolve_rate(o.in.rate, rec);
    const std::size_t n = rec.axes.front().values.size();
    ImuCharacterisation::Settings settings;
    settings.seed = 0;
    settings.closed_loop = false;
    ImuCharacterisation c(settings, rec, rate, 0.0, u.path, "");
    json rows = json::array(), curves = json::array();
    for (std::size_t i = 0; i < rec.axes.size(); ++i) {
        const Series &series = rec.axes[i];
        const std::string unit = axis_unit(series, o.in.units);
        if (unit != "deg/s" && unit != "rad/s" && unit != "m/s^2")
            throw CommandError{2, u.path + ": " + series.column +
                                      ": unit unknown: give --units deg/s or rad/s for the gyro columns"};
        c.add(series, unit);
    }
    for (const AxisView &v : c.axes()) {
        const gyrf_imu_axis &a = v.a;
        json r;
        r["unit"] = u.name;
        r["file"] = u.path;
        r["status"] = "ok";
        r["reason"] = "";
        r["axis"] = a.name;
        r["sensor"] = a.accelerometer ? "accelerometer" : "gyroscope";
        r["si_unit"] = a.accelerometer ? "m/s^2" : "rad/s";
        r["samples"] = n;
        r["rate_hz"] = rate;
        r["hours"] = static_cast<double>(n) / rate / 3600.0;
        r["gaps"] = rec.gaps;
        // A fitted term: its value, and its sigma when resolved, else its upper bound.
        auto put = [&r](const std::string &key, const gyrf_imu_estimate &e, bool with_upper) {
            r[key] = num(e.value);
            r[key + "_sigma"] = num(e.resolved ? e.sigma : NAN);
            r[key + "_resolved"] = e.resolved != 0;
            if (with_upper)
                r[key + "_upper"] = num(e.resolved ? NAN : e.upper);
        };
        put("noise_density", a.noise_density, true);
        r["bias_instability"] = num(a.bias_instability);
        r["bias_instability_low"] = num(a.bias_instability_low);
        r["bias_instability_high"] = num(a.bias_instability_high);
        r["bias_instability_tau"] = num(a.bias_instability_tau);
        r["bias_instability_resolved"] = a.bias_instability_resolved != 0;
        put("b_coefficient", a.b_coefficient, false);
        put("random_walk", a.random_walk, true);
        r["fit_median_rel_error"] = num(a.fit_median_rel_error);
        r["fit_worst_ratio"] = num(a.fit_worst_ratio);
        r["fit_chi2_per_dof"] = num(a.fit_chi2_per_dof);
        r["fit_tau_min"] = num(a.fit_tau_min);
        r["fit_tau_max"] = num(a.fit_tau_max);
        r["record_long_enough"] = !std::isfinite(a.hours_for_random_walk_20pct) && !a.hours_is_lower_bound;
        r["hours_for_random_walk_20pct"] = num(a.hours_for_random_walk_20pct);
        rows.push_back(r);
        json dev = json::array();
        for (double d : v.dev)
            dev.push_back(num(d));
        curves.push_back({{"axis", a.name}, {"sensor", r["sensor"]}, {"tau", v.tau}, {"dev", dev}});
    }
    return {{"rows", rows}, {"curves", curves}};
}

// One failed row standing for the whole unit.
json failed_rows(const Unit &u, const std::string &reason)
{
    json r;
    for (const std::string &c : row_columns())
        r[c] = nullptr;
    r["unit"] = u.name;
    r["file"] = u.path;
    r["status"] = "failed";
    r["reason"] = reason;
    r["axis"] = "";
    r["sensor"] = "";
    return json::array({r});
}

} // namespace gyrf_tool::batch
