// Recordings stored as ROS bags (MCAP, ROS 1 .bag, ROS 2 .db3 or bag folder),
// read through the library's "bag:" source into the same Recording a text
// file gives: one Series per chosen channel, the message stamps as the time
// column (so the rate and gaps come from the sample grid as for a text file
// with a time column).
#pragma once

#include "input.hpp"

#include <string>

namespace gyrf_tool {

// Whether path is a bag by its first bytes (or a folder with metadata.yaml).
bool is_bag_path(const std::string &path);

// columns: "" for the gyro axes (gyro_x,gyro_y,gyro_z), else a comma list
// of channel names (gyro_x .. accel_z, or gx gy gz ax ay az) or 0-based
// indices 0..5. Each Series' unit is set ("rad/s", "m/s^2"). A stamp
// summary line goes to stderr (topic, type, count, stamp source, stamps that
// went back or repeated). Throws InputError naming the file (and the topic
// and message where a message fails).
Recording read_bag_recording(const std::string &path, const std::string &columns, double scale, const BagChoice &bag);

} // namespace gyrf_tool
