// `gyrf identify`: AR drift-model identification of one recorded gyro axis.
#pragma once

#include <CLI/CLI.hpp>

namespace gyrf_tool {

// Registers the subcommand on app; its callback runs the command and stores
// the process exit status in *exit_status.
void add_identify_command(CLI::App &app, int *exit_status);

} // namespace gyrf_tool
