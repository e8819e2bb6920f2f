// Which sensor axis (x, y or z) a channel's name names: the rule that lets a
// lot put a bag's `gyro_x` and a text file's `gx_dps` in one group and the
// plots colour x, y and z alike whatever the file called them. Rule and
// examples: docs/fleet.md "Axes of a lot".
#pragma once

#include <string_view>

namespace gyrf::core::imu {

// 0, 1, 2 for x, y, z when `name` names one axis of that sensor
// unambiguously, else -1. The name is cut into words at every character
// that is not a letter or a digit and at each lower-to-upper case change
// ("gyroX" is "gyro", "x"). A word names axis a when it is the letter alone
// ("x"), or the letter after or before a prefix of the sensor ("gx", "wx",
// "xgyro", "ax", "accx"). Letters standing alone outrank letters in words
// ("GyX" is x: "gy" is the prefix). The name names an axis when the words of
// the ranking kind name exactly one letter; two different letters ("x_y"),
// or none ("temp", "imu0"), are ambiguous.
int sensor_axis_of_name(std::string_view name, bool accelerometer);

} // namespace gyrf::core::imu
