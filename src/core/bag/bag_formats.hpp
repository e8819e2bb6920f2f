// The bag formats libgyrf knows, one table: each row's name, what messages
// call it, its usual extension, the probe of its first bytes, and whether
// this build reads it (Meson features mcap, rosbag1, rosbag2). The one
// sniffer of the library, the tool and the bindings (gyrf_bag_probe). Pure
// code but for probe_bag_path's stat and read of 16 bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gyrf::core::bag {

struct BagFormatInfo {
    const char *name;        // "mcap", "ros1", "ros2-sqlite": gyrf_bag_format_name
    const char *description; // "MCAP", "ROS 1 bag", "ROS 2 SQLite bag" (the Container's format_name)
    const char *a_file;      // "an MCAP file", for "... and this libgyrf was built without X support"
    const char *feature;     // "MCAP", "ROS 1 bag", "ROS 2 SQLite"
    const char *extension;   // ".mcap", ".bag", ".db3"
    bool (*probe)(const std::uint8_t *head, std::size_t n); // the format's magic at the start of a file
    bool built;
};

// Row i (0, 1, ... up to nullptr).
const BagFormatInfo *find_bag_format(int index);
// The row whose probe takes these first bytes, nullptr for none.
const BagFormatInfo *bag_format_of(const std::uint8_t *head, std::size_t n);

// What a path is, by its form: a row index for a bag file (its first 16
// bytes; an empty file, a FIFO or a device by its extension, never read:
// that would block or consume it), kBagFolder for a folder holding
// metadata.yaml (a ROS 2 bag), kNotBag otherwise (missing included). Does not
// throw.
constexpr int kNotBag = -1, kBagFolder = -2;
int probe_bag_path(const std::string &path);

} // namespace gyrf::core::bag
