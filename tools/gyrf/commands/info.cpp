// gyrf info FILE: what a recording holds before any analysis. A bag: its
// format and topics (type, message count, whether it holds an IMU reading),
// and for each IMU topic the rate and span from its stamps, the gaps, and
// the stamps that go back or repeat. A text file: its columns, rows, rate.
#include "stamp_json.hpp"
#include "bag_input.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "input.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <iostream>

namespace gyrf_tool {

namespace {

struct InfoOptions {
    std::string file, topic, column, time_column;
    bool json = false;
};

nlohmann::json stamp_summary(const Recording &r)
{
    nlohmann::json j;
    const std::size_t n = r.axes.empty() ? 0 : r.axes[0].values.size();
    j["samples"] = n;
    const double span = r.time_s.size() > 1 ? r.time_s.back() - r.time_s.front() : 0.0;
    j["duration_s"] = span;
    j["rate_hz"] = r.time_rate_hz ? nlohmann::json(*r.time_rate_hz) : nlohmann::json(nullptr);
    j["gaps"] = r.gaps;
    j["missing_samples"] = r.missing_samples;
    j["largest_gap_samples"] = r.largest_gap;
    j["jitter_s"] = r.time_jitter_s;
    // The grid's figures beside them, under the names every command's
    // "stamps" uses (rate_hz, gaps, missing_samples agree by construction).
    const nlohmann::json q = stamp_json(r);
    if (q.is_object())
        j.update(q);
    return j;
}

void print_stamps(const nlohmann::json &s)
{
    const double rate = s["rate_hz"].is_null() ? 0.0 : s["rate_hz"].get<double>();
    std::printf("    %zu samples over %.6g s", s["samples"].get<std::size_t>(), s["duration_s"].get<double>());
    if (rate > 0.0)
        std::printf(", %.6g Hz from the stamps", rate);
    std::printf("; gaps %llu (%llu samples missing, largest %llu)", s["gaps"].get<unsigned long long>(),
                s["missing_samples"].get<unsigned long long>(), s["largest_gap_samples"].get<unsigned long long>());
    if (s.contains("out_of_order"))
        std::printf("; stamps back %llu, repeated %llu", s["out_of_order"].get<unsigned long long>(),
                    s["duplicates"].get<unsigned long long>());
    std::printf("\n");
    if (s.contains("jitter_rms_periods")) {
        const nlohmann::json &q = s;
        std::printf("    stamps: jitter %.3g periods rms, %llu late, longest step %.3g s", q["jitter_rms_periods"].get<double>(),
                    q["late_stamps"].get<unsigned long long>(), q["longest_step_s"].get<double>());
        if (q["sequence_counter"].get<bool>())
            std::printf("; sequence counter: %llu stalls (%llu periods, longest %.3g s), the gaps its jumps",
                        q["stalls"].get<unsigned long long>(), q["stall_periods"].get<unsigned long long>(),
                        q["longest_stall_s"].get<double>());
        if (q["host_bursts"].get<bool>())
            std::printf("; host stamps of buffered bursts");
        std::printf("\n");
    }
}

int run_info(const InfoOptions &o)
{
    nlohmann::json out;
    out["file"] = o.file;
    if (o.file != "-" && is_bag_path(o.file)) {
        std::size_t count = 0;
        const char *format = nullptr;
        if (gyrf_bag_topics(o.file.c_str(), nullptr, 0, &count, &format) != GYRF_OK)
            throw CommandError{2, gyrf_source_open_error()};
        std::vector<gyrf_bag_topic> topics(count);
        for (auto &t : topics)
            t.struct_size = sizeof t;
        if (gyrf_bag_topics(o.file.c_str(), topics.data(), topics.size(), &count, nullptr) != GYRF_OK)
            throw CommandError{2, gyrf_source_open_error()};
        out["format"] = format;
        out["topics"] = nlohmann::json::array();
        if (!o.json)
            std::printf("%s: %s, %zu topic(s)\n", o.file.c_str(), format, topics.size());
        for (std::size_t ti = 0; ti < topics.size(); ++ti) {
            const gyrf_bag_topic &t = topics[ti];
            if (!o.topic.empty() && o.topic != t.name)
                continue;
            nlohmann::json j{{"name", t.name}, {"type", t.type}, {"messages", t.messages}, {"holds_imu", t.holds_imu == 1}};
            if (t.device_id != 0)
                j["device_id"] = t.device_id;
            if (t.last_ns > t.first_ns)
                j["receive_span_s"] = // (unsigned: two int64 stamps can lie more than 2^63 ns apart)
                    static_cast<double>(static_cast<std::uint64_t>(t.last_ns) - static_cast<std::uint64_t>(t.first_ns)) * 1e-9;
            // A flight log lists samples (a FIFO message or a batch block holds several).
            const bool flight_log = std::strncmp(t.type, "px4/", 4) == 0 || std::strncmp(t.type, "ardupilot/", 10) == 0;
            if (!o.json) {
                std::printf("  %-32s %-36s %10llu %s%s", printable(t.name).c_str(), printable(t.type).c_str(),
                            static_cast<unsigned long long>(t.messages), flight_log ? "samples " : "messages",
                            t.holds_imu ? "  (IMU)" : "");
                // Decimal as the parameter or field holds it, then its bytes:
                // PX4 and ArduPilot pack bus type (3 bits), bus (5), address
                // (8) and device type (8) alike (PX4 drivers/device/Device.hpp,
                // ArduPilot AP_HAL/Device.h: DeviceStructure).
                if (t.device_id != 0)
                    std::printf("  device id %u (bus type %u, bus %u, address 0x%02x, devtype 0x%02x)", t.device_id,
                                t.device_id & 7u, (t.device_id >> 3) & 31u, (t.device_id >> 8) & 255u,
                                (t.device_id >> 16) & 255u);
                std::printf("\n");
            }
            if (t.holds_imu && t.messages > 0) {
                // The stamps, read through the same path as every command.
                // By its place in the list: the name in the struct is cut
                // at 255 bytes and at a NUL, the topic's own is not.
                const Recording r = read_bag_recording(o.file, "gyro_x", 1.0, BagChoice{"", "", static_cast<long>(ti), true});
                nlohmann::json s = stamp_summary(r);
                j["channels"] = nlohmann::json::array();
                for (const auto &[name, unit] : r.channels)
                    j["channels"].push_back({{"name", name}, {"unit", unit}});
                const std::uint64_t back = r.stamps_back, dup = r.stamps_repeated;
                s["out_of_order"] = back;
                s["duplicates"] = dup;
                j["stamps"] = s;
                j["samples"] = r.axes.empty() ? 0 : r.axes[0].values.size();
                j["notes"] = r.notes;
                if (!o.json) {
                    print_stamps(s);
                    std::printf("    channels:");
                    for (const auto &[name, unit] : r.channels)
                        std::printf(" %s (%s)", name.c_str(), unit.c_str());
                    std::printf("\n");
                    for (const std::string &n : r.notes)
                        std::printf("    warning: %s\n", printable(n).c_str());
                }
            }
            out["topics"].push_back(j);
        }
    } else {
        const Recording r = read_recording(o.file, o.column, o.time_column, 1.0);
        const std::vector<std::string> &header = r.header;
        out["format"] = "text";
        out["columns"] = header;
        out["rows"] = r.axes.empty() ? 0 : r.axes[0].values.size();
        out["rate_hz_preamble"] = r.rate_hz ? nlohmann::json(*r.rate_hz) : nlohmann::json(nullptr);
        if (!r.time_s.empty())
            out["stamps"] = stamp_summary(r);
        if (!o.json) {
            std::printf("%s: text, %zu rows", o.file.c_str(), out["rows"].get<std::size_t>());
            if (!header.empty()) {
                std::printf(", columns:");
                for (const auto &h : header)
                    std::printf(" %s", h.c_str());
            }
            if (r.rate_hz)
                std::printf(", Fs %.6g Hz", *r.rate_hz);
            std::printf("\n");
            if (!r.time_s.empty())
                print_stamps(out["stamps"]);
        }
    }
    if (o.json)
        // Names from the file need not be UTF-8 (a Latin-1 type name): such
        // bytes are written as U+FFFD, not refused.
        std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
}

} // namespace

void add_info_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<InfoOptions>();
    CLI::App *cmd = app.add_subcommand("info", "What a recording holds: a bag's topics, types, counts, rates, span, "
                                               "gaps; a text file's columns and rows");
    cmd->add_option("FILE", o->file, "A bag (.mcap, ROS 1 .bag, ROS 2 .db3 or bag folder) or a text recording")->required();
    cmd->add_option("--topic", o->topic, "Bag: only this topic");
    cmd->add_option("--column", o->column, "Text: the column whose rows are counted (default: first numeric)");
    cmd->add_option("--time-column", o->time_column, "Text: stamps in s (index or name): rate, span and gaps");
    cmd->add_flag("--json", o->json, "JSON on stdout");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_info(*o); }); });
}

} // namespace gyrf_tool
