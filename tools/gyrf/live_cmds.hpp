// `gyrf devices`, `gyrf record`, `gyrf live`: live gyros (see live_cmds.cpp).
#pragma once

#include <CLI/CLI.hpp>

namespace gyrf_tool {

void add_live_commands(CLI::App &app, int *exit_status);

} // namespace gyrf_tool
