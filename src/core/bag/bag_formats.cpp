#include "bag/bag_formats.hpp"

#include "util/name_table.hpp"

#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef GYRF_HAVE_MCAP
#define GYRF_HAVE_MCAP 0
#endif
#ifndef GYRF_HAVE_ROSBAG1
#define GYRF_HAVE_ROSBAG1 0
#endif
#ifndef GYRF_HAVE_ROSBAG2
#define GYRF_HAVE_ROSBAG2 0
#endif

namespace gyrf::core::bag {

namespace {

bool starts_with(const std::uint8_t *head, std::size_t n, const char *magic, std::size_t m)
{
    return n >= m && std::memcmp(head, magic, m) == 0;
}

// MCAP: the 8-byte magic 0x89 "MCAP0\r\n" (MCAP specification, "Magic").
bool probe_mcap(const std::uint8_t *h, std::size_t n) { return starts_with(h, n, "\x89MCAP0\r\n", 8); }
// ROS 1: "#ROSBAG V" and the version (ROS bag format 2.0: "#ROSBAG V2.0\n");
// another version is the reader's to refuse by name.
bool probe_rosbag1(const std::uint8_t *h, std::size_t n) { return starts_with(h, n, "#ROSBAG V", 9); }
// ROS 2 .db3: an SQLite 3 database ("SQLite format 3\0", SQLite file format 1.3).
bool probe_sqlite(const std::uint8_t *h, std::size_t n) { return starts_with(h, n, "SQLite format 3", 15); }
// PX4 ULog: "ULog" 0x01 0x12 0x35 and the version byte (PX4 "ULog File Format", header).
bool probe_ulog(const std::uint8_t *h, std::size_t n) { return starts_with(h, n, "ULog\x01\x12\x35", 7); }
// ArduPilot DataFlash: the message header A3 95 and type 128, the FMT
// message that opens every log (AP_Logger's LogStructure.h).
bool probe_dataflash(const std::uint8_t *h, std::size_t n) { return starts_with(h, n, "\xA3\x95\x80", 3); }

const BagFormatInfo kBagFormats[] = {
    {"mcap", "MCAP", "an MCAP file", "MCAP", ".mcap", probe_mcap, GYRF_HAVE_MCAP != 0},
    {"ros1", "ROS 1 bag", "a ROS 1 bag", "ROS 1 bag", ".bag", probe_rosbag1, GYRF_HAVE_ROSBAG1 != 0},
    {"ros2-sqlite", "ROS 2 SQLite bag", "a ROS 2 SQLite bag", "ROS 2 SQLite", ".db3", probe_sqlite, GYRF_HAVE_ROSBAG2 != 0},
    {"ulog", "PX4 ULog", "a PX4 ULog", "PX4 ULog", ".ulg", probe_ulog, GYRF_HAVE_BAGS != 0},
    {"dataflash", "ArduPilot DataFlash log", "an ArduPilot DataFlash log", "ArduPilot DataFlash", ".bin", probe_dataflash,
     GYRF_HAVE_BAGS != 0},
};

bool has_extension(const std::string &path, const char *ext)
{
    const std::size_t n = std::strlen(ext);
    return path.size() > n && path.compare(path.size() - n, n, ext) == 0;
}

int by_extension(const std::string &path)
{
    for (int i = 0; find_bag_format(i); ++i)
        if (has_extension(path, find_bag_format(i)->extension))
            return i;
    return kNotBag;
}

} // namespace

const BagFormatInfo *find_bag_format(int index)
{
    return row_of_value(kBagFormats, index);
}

const BagFormatInfo *bag_format_of(const std::uint8_t *head, std::size_t n)
{
    for (const BagFormatInfo &f : kBagFormats)
        if (f.probe(head, n))
            return &f;
    return nullptr;
}

int probe_bag_path(const std::string &path)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return kNotBag;
    if (S_ISDIR(st.st_mode))
        return ::stat((path + "/metadata.yaml").c_str(), &st) == 0 ? kBagFolder : kNotBag;
    if (!S_ISREG(st.st_mode))
        return by_extension(path);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        return by_extension(path);
    std::uint8_t head[16];
    const ssize_t got = ::pread(fd, head, sizeof head, 0);
    ::close(fd);
    if (got <= 0) // empty: a bag by its name, so the error says what it should have been
        return by_extension(path);
    const BagFormatInfo *f = bag_format_of(head, static_cast<std::size_t>(got));
    return f ? static_cast<int>(f - kBagFormats) : kNotBag;
}

} // namespace gyrf::core::bag
