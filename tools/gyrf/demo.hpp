// `gyrf demo`: the whole method on the bundled recording (see demo.cpp).
#pragma once

#include <CLI/CLI.hpp>

namespace gyrf_tool {

void add_demo_command(CLI::App &app, int *exit_status);

} // namespace gyrf_tool
