// `gyrf simulate`, `gyrf filter` and `gyrf mc`: the drift estimators from the
// command line.
#pragma once

#include <CLI/CLI.hpp>

namespace gyrf_tool {

void add_estimator_commands(CLI::App &app, int *exit_status);

} // namespace gyrf_tool
