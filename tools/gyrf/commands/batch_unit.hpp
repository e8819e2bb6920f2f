// One unit of gyrf batch: the lot's options, its units as the library
// finds them, one unit's rows (run in the batch's child process) and the
// row standing for a failed unit. The batch itself: batch.cpp.
#pragma once

#include "common.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace gyrf_tool::batch {

struct BatchOptions {
    std::vector<std::string> inputs;
    std::string out, limits, summary, plot, journal, report;
    std::vector<std::string> axis_map; // NAME=AXIS (x, y, z, or none: a group of its own)
    InputOptions in; // in.file unused: each unit's path
    unsigned jobs = 0;
    double k = 0.0;              // 0: not given (the limits' k_sigma, else 4)
    double unit_timeout = 600.0; // s per unit; 0: none
    bool quiet = false, retry_failed = false;
};

struct Unit {
    std::string path, name;
};

bool ends_with(const std::string &s, const std::string &tail);

// The units of the inputs (directories or list files), as the library finds
// them (gyrf_lot_units, gyrf-lot.h), the batch's own outputs left out; what
// the walk said on stderr unless quiet. Throws CommandError.
std::vector<Unit> find_units(const std::vector<std::string> &inputs, const std::vector<std::string> &outputs,
                             bool quiet);

// A fingerprint of what decides a unit's result besides its file: the
// library's version and every input option. A journal entry made with
// other options is not reused.
std::string fingerprint(const BatchOptions &o);

// The file's size and modification time (null when it cannot be read).
nlohmann::json file_identity(const std::string &path);

// A finite number, or null.
nlohmann::json num(double v);

// The rows and curves of one unit. Throws on failure.
nlohmann::json characterise(const Unit &u, const BatchOptions &o);

// One failed row standing for the whole unit.
nlohmann::json failed_rows(const Unit &u, const std::string &reason);

} // namespace gyrf_tool::batch
