// `gyrf paper`: the method paper's Tables 1 and 2 rerun (see paper.cpp).
#pragma once

#include <CLI/CLI.hpp>

namespace gyrf_tool {

void add_paper_command(CLI::App &app, int *exit_status);

} // namespace gyrf_tool
