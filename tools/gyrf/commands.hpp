// The tool's subcommands: one function per source file adds its subcommand(s)
// to the CLI11 app, and kCommands lists them in the order `gyrf --help` shows
// them. A new subcommand is its .cpp (defining an add function declared here),
// its row in kCommands, and its file in meson.build.
#pragma once

#include <CLI/CLI.hpp>

namespace gyrf_tool {

// Adds the subcommand(s) to app; each sets *exit_status when it runs.
using AddCommands = void (*)(CLI::App &app, int *exit_status);

void add_identify_command(CLI::App &app, int *exit_status);   // identify.cpp
void add_allan_command(CLI::App &app, int *exit_status);      // allan.cpp
void add_estimator_commands(CLI::App &app, int *exit_status); // estimate_cmds.cpp: simulate, filter, mc
void add_paper_command(CLI::App &app, int *exit_status);      // paper.cpp
void add_demo_command(CLI::App &app, int *exit_status);       // demo.cpp
void add_live_commands(CLI::App &app, int *exit_status);      // live_cmds.cpp: devices, record, live
void add_info_command(CLI::App &app, int *exit_status);       // info.cpp
void add_imu_command(CLI::App &app, int *exit_status);        // imu.cpp
void add_batch_command(CLI::App &app, int *exit_status);      // batch.cpp

inline constexpr AddCommands kCommands[] = {
    add_identify_command, add_allan_command, add_estimator_commands,
    add_imu_command,      add_batch_command,    add_paper_command, add_demo_command,  add_live_commands, add_info_command,
};

} // namespace gyrf_tool
