// Opening a recording as a bag, whatever its format: an MCAP file, a ROS 1
// bag, a ROS 2 SQLite .db3, or a ROS 2 bag folder (metadata.yaml with its
// .db3 or .mcap files, read in the order metadata.yaml lists them). MCAP and
// ROS 1 files are memory-mapped and parsed in place. Formats this build left
// out (Meson features mcap, rosbag1, rosbag2) are refused with
// Error(unsupported).
#pragma once

#include "bag/container.hpp"
#include "bag/imu_stream.hpp"

#include <memory>
#include <string>

namespace gyrf::core::bag {

// Throws Error(io) for a missing or unreadable file, Error(bad_data) naming
// the file for one that is none of the formats or is corrupt where its
// layout is read (header, index, summary), Error(unsupported) for a format or
// compression this build lacks.
std::unique_ptr<Container> open_bag(const std::string &path);

// The IMU samples of a topic of the bag ("" for the default choice): the
// container's own stream (a PX4 ULog) or an ImuReader over its messages
// (field as ImuReader takes it; a ULog refuses one). Throws as ImuReader.
std::unique_ptr<ImuStream> open_imu_stream(Container &bag, const std::string &topic, const std::string &field);

} // namespace gyrf::core::bag
