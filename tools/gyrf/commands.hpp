// The tool's subcommands: one add function per subcommand adds it to the
// CLI11 app, and kCommands lists them, one row each, in the order `gyrf
// --help` shows them. A new subcommand is its add function (in a .cpp of
// commands/), its declaration and row here, and its file in meson.build.
#pragma once

#include <CLI/CLI.hpp>

namespace gyrf_tool {

// Adds the subcommand to app; it sets *exit_status when it runs.
using AddCommands = void (*)(CLI::App &app, int *exit_status);

void add_identify_command(CLI::App &app, int *exit_status);   // identify.cpp
void add_allan_command(CLI::App &app, int *exit_status);      // allan.cpp
void add_simulate_command(CLI::App &app, int *exit_status);   // estimate_cmds.cpp
void add_filter_command(CLI::App &app, int *exit_status);     // estimate_cmds.cpp
void add_mc_command(CLI::App &app, int *exit_status);         // estimate_cmds.cpp
void add_paper_command(CLI::App &app, int *exit_status);      // paper.cpp
void add_demo_command(CLI::App &app, int *exit_status);       // demo.cpp
void add_devices_command(CLI::App &app, int *exit_status);    // live_cmds.cpp
void add_record_command(CLI::App &app, int *exit_status);     // live_cmds.cpp
void add_live_command(CLI::App &app, int *exit_status);       // live_cmds.cpp
void add_monitor_command(CLI::App &app, int *exit_status);    // live_cmds.cpp
void add_info_command(CLI::App &app, int *exit_status);       // info.cpp
void add_imu_command(CLI::App &app, int *exit_status);        // imu.cpp
void add_batch_command(CLI::App &app, int *exit_status);      // batch.cpp

inline constexpr AddCommands kCommands[] = {
    add_identify_command, add_allan_command, add_simulate_command, add_filter_command, add_mc_command,
    add_imu_command,      add_batch_command, add_paper_command,    add_demo_command,   add_devices_command,
    add_record_command,   add_live_command,  add_monitor_command, add_info_command,
};

} // namespace gyrf_tool
