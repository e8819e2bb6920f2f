// `gyrf allan`: Allan-family deviation of one recorded gyro axis, with
// confidence intervals and the IEEE Std 952 noise terms.
#pragma once

#include <CLI/CLI.hpp>

namespace gyrf_tool {

void add_allan_command(CLI::App &app, int *exit_status);

} // namespace gyrf_tool
