#include "bag_input.hpp"
#include "time_grid.hpp"

#include <gyrf/gyrf.h>

#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <iostream>
#include <memory>

namespace gyrf_tool {

namespace {

// a - b in ns as a double, without signed overflow (two int64 stamps from a
// file can lie more than 2^63 ns apart).
double span_ns(std::int64_t a, std::int64_t b)
{
    return a >= b ? static_cast<double>(static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b))
                  : -static_cast<double>(static_cast<std::uint64_t>(b) - static_cast<std::uint64_t>(a));
}

struct SourceCloser {
    void operator()(gyrf_source *s) const { gyrf_source_close(s); }
};

const char *const kChannels[] = {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
const char *const kShort[] = {"gx", "gy", "gz", "ax", "ay", "az"};

std::size_t channel_index(const std::string &name, const std::string &path, std::size_t axes)
{
    for (std::size_t i = 0; i < 6; ++i)
        if (name == kChannels[i] || name == kShort[i] || name == std::to_string(i)) {
            if (i >= axes)
                throw InputError(path + ": --column " + name + ": the topic's type has no accelerometer (channels gyro_x, "
                                        "gyro_y, gyro_z)");
            return i;
        }
    throw InputError(path + ": --column: no channel \"" + name + "\" in a bag (gyro_x, gyro_y, gyro_z, accel_x, accel_y, "
                            "accel_z, or gx .. az, or 0 .. 5)");
}

// '?' and '&' would end the bag path or an option inside the URI.
void check_uri_text(const std::string &text, const char *what)
{
    if (text.find_first_of("?&") != std::string::npos)
        throw InputError(std::string(what) + " \"" + text + "\" contains '?' or '&', which a bag URI cannot carry");
}

} // namespace

bool is_bag_path(const std::string &path)
{
    int format = GYRF_BAG_NONE;
    return gyrf_bag_probe(path.c_str(), &format) == GYRF_OK && format != GYRF_BAG_NONE;
}

Recording read_bag_recording(const std::string &path, const std::string &columns, double scale, const BagChoice &bag)
{
    check_uri_text(path, "bag path");
    check_uri_text(bag.topic, "--topic");
    check_uri_text(bag.field, "--field");
    std::string uri = "bag:" + path;
    std::string sep = "?";
    if (!bag.topic.empty()) {
        uri += sep + "topic=" + bag.topic;
        sep = "&";
    } else if (bag.topic_index >= 0) {
        uri += sep + "topic_index=" + std::to_string(bag.topic_index);
        sep = "&";
    }
    if (!bag.field.empty())
        uri += sep + "field=" + bag.field;
    gyrf_source *raw = nullptr;
    if (gyrf_source_open(&raw, uri.c_str()) != GYRF_OK)
        throw InputError(gyrf_source_open_error());
    const std::unique_ptr<gyrf_source, SourceCloser> src(raw);
    std::size_t axes = 0;
    gyrf_source_info(raw, &axes, nullptr, nullptr);

    std::vector<std::size_t> chosen;
    if (columns.empty()) {
        chosen = {0, 1, 2};
    } else {
        std::size_t start = 0;
        for (;;) {
            const std::size_t comma = columns.find(',', start);
            const std::string name = columns.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            chosen.push_back(channel_index(name, path, axes));
            if (comma == std::string::npos)
                break;
            start = comma + 1;
        }
    }

    Recording rec;
    rec.file = path;
    rec.time_column = "header stamp";
    rec.row_name = "message";
    for (std::size_t c : chosen) {
        Series s;
        s.file = path;
        s.row_name = "message";
        s.column = kChannels[c];
        s.column_index = c;
        const char *unit = nullptr;
        gyrf_source_channel(raw, c, nullptr, &unit);
        s.unit = unit ? unit : "";
        rec.axes.push_back(std::move(s));
    }
    constexpr std::size_t kBlock = 1 << 14;
    std::vector<std::int64_t> t(kBlock);
    std::vector<double> v(kBlock * axes);
    std::vector<std::int64_t> stamps;
    std::size_t count = 0;
    for (;;) {
        if (gyrf_source_read_ns(raw, t.data(), v.data(), kBlock, &count, 0) != GYRF_OK)
            throw InputError(gyrf_source_last_error(raw));
        if (count == 0) {
            int ended = 0;
            gyrf_source_ended(raw, &ended);
            if (ended)
                break;
            continue;
        }
        stamps.insert(stamps.end(), t.begin(), t.begin() + static_cast<long>(count));
        for (std::size_t k = 0; k < chosen.size(); ++k) {
            Series &s = rec.axes[k];
            for (std::size_t i = 0; i < count; ++i) {
                s.values.push_back(v[i * axes + chosen[k]] * scale);
                s.lines.push_back(s.values.size()); // 1-based message number
            }
        }
    }
    if (stamps.empty())
        throw InputError(path + ": the topic has no messages");
    std::uint64_t back = 0, repeated = 0;
    gyrf_source_stamp_stats(raw, &back, &repeated);
    rec.stamps_back = back;
    rec.stamps_repeated = repeated;
    for (std::size_t c = 0; c < axes; ++c) {
        const char *name = nullptr, *unit = nullptr;
        gyrf_source_channel(raw, c, &name, &unit);
        rec.channels.emplace_back(name ? name : "", unit ? unit : "");
    }

    // Stamps relative to the first: seconds since the epoch in a double would
    // keep only ~0.2 us.
    rec.time_s.reserve(stamps.size());
    for (std::int64_t s : stamps)
        rec.time_s.push_back(span_ns(s, stamps.front()) * 1e-9);
    const char *notes = nullptr;
    if (gyrf_source_notes(raw, &notes) == GYRF_OK && notes && *notes) {
        std::istringstream lines(notes);
        for (std::string line; std::getline(lines, line);)
            rec.notes.push_back(line);
    }
    if (!bag.quiet) {
        for (const std::string &n : rec.notes)
            std::fprintf(stderr, "gyrf: warning: %s\n", n.c_str());
        std::fprintf(stderr, "gyrf: %s: %zu messages", path.c_str(), stamps.size());
        if (back > 0 || repeated > 0)
            std::fprintf(stderr, "; %llu stamp(s) went back, %llu repeated the previous one",
                         static_cast<unsigned long long>(back), static_cast<unsigned long long>(repeated));
        std::fprintf(stderr, "\n");
    }
    if (back == 0) {
        // The library's grid of the source's stamps: with header.seq where
        // the type has one (losses told from stalls); where no grid fits (a
        // rate change), the stamps' own fit names the message at fault.
        TimeGrid grid;
        grid.quality.struct_size = sizeof grid.quality;
        std::size_t count = 0;
        std::vector<gyrf_stamp_hole> holes;
        bool fitted = stamps.size() > 1 && gyrf_source_stamp_quality(raw, &grid.quality) == GYRF_OK &&
                      gyrf_source_stamp_holes(raw, nullptr, 0, &count) == GYRF_OK;
        if (fitted) {
            holes.resize(count);
            fitted = gyrf_source_stamp_holes(raw, holes.data(), holes.size(), &count) == GYRF_OK;
        }
        if (fitted) {
            grid.period_s = 1.0 / grid.quality.rate_hz;
            for (const gyrf_stamp_hole &h : holes)
                grid.holes.emplace_back(static_cast<std::size_t>(h.index), h.periods);
            apply_time_grid(rec, grid);
        } else {
            analyse_time(rec);
        }
    } else if (stamps.size() > 1 && stamps.back() > stamps.front()) {
        // No grid fits stamps that go back: the rate from the span, no gap search.
        rec.time_rate_hz = static_cast<double>(stamps.size() - 1) * 1e9 / span_ns(stamps.back(), stamps.front());
        std::fprintf(stderr, "gyrf: %s: rate %.6g Hz from the stamps' span (no gap search: stamps go back)\n", path.c_str(),
                     *rec.time_rate_hz);
    }
    return rec;
}

} // namespace gyrf_tool
