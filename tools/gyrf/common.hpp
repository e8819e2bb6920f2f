// Pieces every gyrf subcommand shares: failures with exit status, and running
// a command body so that each failure becomes one message on stderr.
#pragma once

#include "input.hpp"

#include <gyrf/gyrf.h>

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>

namespace gyrf_tool {

// A number > 0 and finite (CLI::PositiveNumber lets nan and inf through).
inline const CLI::Validator kPositiveFinite(
    [](std::string &text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || !(v > 0.0))
            return "must be a finite number > 0: " + text.substr(0, 40);
        return {};
    },
    "POSITIVE");

// The input options every file-reading subcommand (identify, allan, filter)
// shares, and how they are declared: one place for their names, checks and
// help. time_use / units_use finish the help of --time-column and --units.
struct InputOptions {
    std::string file, column, time_column, scale = "1", units = "none";
    std::string topic, field; // a bag's topic and gyro field ("": automatic)
    std::string accel_column, accel_scale = "1"; // accelerometer columns (m/s^2 after accel_scale)
    double rate = 0.0; // 0: from the file
    bool regular_file_only = false; // refuse FIFOs and devices (gyrf batch: never block on a writer)
};

inline void add_input_options(CLI::App *cmd, InputOptions &in, const std::string &time_use,
                              const std::string &units_use)
{
    cmd->add_option("FILE", in.file,
                    "Recording: CSV/TSV/whitespace text, .gz read directly, - for stdin; or a bag: .mcap, ROS 1 .bag, "
                    "ROS 2 .db3 or bag folder")
        ->required();
    cmd->add_option("--topic", in.topic, "Bag or flight-log topic to read (default: the only sensor_msgs/Imu topic; a PX4 ULog: sensor_combined, an ArduPilot log: IMU; an instance as NAME/N)");
    cmd->add_option("--accel-column", in.accel_column,
                    "Accelerometer column(s), after the --column ones: their values x --accel-scale are m/s^2 "
                    "(a bag: accel_x,accel_y,accel_z)");
    cmd->add_option("--accel-scale", in.accel_scale, "Multiply the accelerometer columns, e.g. 9.80665 (g to m/s^2)");
    cmd->add_option("--field", in.field,
                    "Bag: the gyro vector's field in a vendor message type, e.g. imu.angular_velocity (default: found "
                    "by name)");
    cmd->add_option("--rate", in.rate, "Sample rate in Hz (default: the file's Fs preamble)")->check(kPositiveFinite);
    cmd->add_option("--column", in.column,
                    "Column(s) by 0-based index or header name, comma-separated for several axes (default: first numeric; "
                    "a bag: gyro_x,gyro_y,gyro_z, also accel_x..accel_z)");
    cmd->add_option("--time-column", in.time_column, "Time stamps in s (index or name): rate derived, " + time_use);
    cmd->add_option("--scale", in.scale, "Multiply raw values, e.g. 0.05 or 1/131 (counts to units)");
    cmd->add_option("--units", in.units,
                    "Unit of the (scaled) series: deg/s, rad/s, m/s^2 (accelerometer) or none (default; a bag's "
                    "channels carry theirs), " + units_use)
        ->check(CLI::IsMember({"deg/s", "rad/s", "m/s^2", "none"}));
}

// --seed: the random seed of the particle methods and simulations, 0..2^53
// (the C API's range: seeds are exact doubles).
inline void add_seed_option(CLI::App *cmd, std::uint64_t &seed)
{
    cmd->add_option("--seed", seed, "random seed, 0..2^53 (default " + std::to_string(seed) + ")")
        ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{9007199254740992ull}));
}

// A failure of a command with its exit status (2: bad input or usage, 1: other).
struct CommandError {
    int status;
    std::string message;
};

// The shortest decimal form that reads back to the same double
// (std::to_chars): "0.04", not "0.040000000000000001".
inline std::string shortest(double v)
{
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

// printf's format f of v ("%.4g" by default), "-" when v is not finite.
inline std::string fmt(double v, const char *f = "%.4g")
{
    if (!std::isfinite(v))
        return "-";
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

// "status text: detail", without saying the same thing twice (the detail of
// an allocation failure is often just "out of memory").
inline std::string status_message(gyrf_status st, const std::string &detail)
{
    const std::string text = gyrf_strerror(st);
    if (detail.empty() || detail == text || detail.rfind(text, 0) == 0)
        return detail.empty() ? text : detail;
    return text + ": " + detail;
}

// Exit status for a library status: bad input is 2, everything else 1.
inline int exit_status_of(gyrf_status st)
{
    switch (st) {
    case GYRF_E_INVALID_ARG:
    case GYRF_E_BAD_DATA:
    case GYRF_E_NOT_ENOUGH_DATA: return 2;
    default: return 1;
    }
}

// Text from a file (a topic name, a type) made safe for a terminal: control
// bytes (ESC sequences could recolour or rewrite the screen) become \xNN;
// newlines and tabs stay.
inline std::string printable(const std::string &text)
{
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7f) {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02x", u);
            out += hex;
        } else {
            out += c;
        }
    }
    return out;
}

// Runs body() (returning an exit status); input and command failures become
// "gyrf: <message>" on stderr and their exit status.
template <class F>
int run_command(F &&body)
{
    try {
        return body();
    } catch (const InputError &e) {
        std::cerr << "gyrf: " << printable(e.what()) << "\n";
        return 2;
    } catch (const CommandError &e) {
        std::cerr << "gyrf: " << printable(e.message) << "\n";
        return e.status;
    }
}

// A library message that names a sample ("... sample 17 ...") gets the
// source line of that sample appended: the user knows lines, not indices.
inline std::string with_source_line(std::string detail, const std::string &key, const Series &series)
{
    const std::size_t pos = detail.find(key);
    if (pos != std::string::npos) {
        const std::size_t idx = std::stoul(detail.substr(pos + key.size()));
        if (idx < series.lines.size())
            detail += " (" + series.row_name + " " + std::to_string(series.lines[idx]) + ")";
    }
    return detail;
}

// Sample rate from --rate (0 = not given) or the file's preamble.
inline double resolve_rate(double option_rate, const Series &series)
{
    if (option_rate == 0.0) {
        if (!series.rate_hz)
            throw CommandError{2, series.file + (series.row_name == "message"
                                                     ? ": no sample rate: a bag's rate comes from its stamps, and this topic "
                                                       "has fewer than two distinct ones; give --rate HZ"
                                                     : ": no sample rate: give --rate HZ (the file has no Fs preamble)")};
        if (!(*series.rate_hz > 0.0))
            throw CommandError{2, series.file + ": the file's sample rate is not > 0"};
        return *series.rate_hz;
    }
    if (series.rate_hz && std::abs(*series.rate_hz - option_rate) > 1e-9 * option_rate)
        std::cerr << "gyrf: warning: --rate " << option_rate << " overrides the file's rate " << *series.rate_hz
                  << " Hz\n";
    return option_rate;
}

// Sample rate of a recording: --rate (0 = not given), else its time stamps,
// else its Fs preamble. Disagreements are warned about, --rate winning.
inline double resolve_rate(double option_rate, const Recording &rec)
{
    if (rec.time_rate_hz) {
        if (option_rate == 0.0)
            return *rec.time_rate_hz;
        if (std::abs(*rec.time_rate_hz - option_rate) > 1e-3 * option_rate)
            std::cerr << "gyrf: warning: --rate " << option_rate << " overrides the rate of the time stamps, "
                      << *rec.time_rate_hz << " Hz\n";
        return option_rate;
    }
    return resolve_rate(option_rate, rec.axes.front());
}

// The time stamps' quality, once on stderr when they are not a clean grid
// (gaps, stalls, late stamps, or jitter over a tenth of a period); `uniform`
// says the command treats the samples as evenly spaced (so the user knows
// what that means).
inline void report_gaps(const Recording &rec, bool uniform)
{
    const gyrf_stamp_quality &q = rec.stamp_quality;
    if (q.struct_size == 0 || (q.gaps == 0 && q.stalls == 0 && q.late == 0 && q.jitter_rms <= 0.1))
        return;
    char line[512];
    std::snprintf(line, sizeof line,
                  "stamps at %.6g Hz: jitter %.3g periods rms, %llu late stamp%s, longest step %.3g s", q.rate_hz,
                  q.jitter_rms, static_cast<unsigned long long>(q.late), q.late == 1 ? "" : "s", q.longest_step_s);
    std::cerr << "gyrf: warning: " << rec.file << ": " << rec.time_column << ": " << line
              << (q.bursts ? " (host stamps of buffered bursts)" : "");
    if (q.stalls > 0)
        std::cerr << "; " << q.stalls << " stall" << (q.stalls == 1 ? "" : "s") << " (" << q.stall_periods
                  << " periods, longest " << q.longest_stall_s << " s; the sequence counter shows nothing lost)";
    std::cerr << "\n";
    if (rec.gaps == 0)
        return;
    std::cerr << "gyrf: " << rec.file << ": " << rec.gaps << " gap" << (rec.gaps == 1 ? "" : "s") << " in "
              << rec.time_column << ", " << rec.missing_samples << " sample" << (rec.missing_samples == 1 ? "" : "s")
              << " missing (largest " << rec.largest_gap << " before " << rec.row_name << " " << rec.largest_gap_line << ")"
              << (uniform ? "; analysed as evenly spaced" : "; bridged by prediction-only steps (a gap longer than the model's memory: a restart from its prior)") << "\n";
}

} // namespace gyrf_tool
