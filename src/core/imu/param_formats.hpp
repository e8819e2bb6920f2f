// The parameter files an IMU characterisation is written as: one table of
// output formats (name, description, the file's usual name, writer), rows in
// the order `gyrf imu --format all` writes them. Formats have no public enum:
// the C API numbers them by their row (gyrf_imu_format_name(i)) and writes
// them by name. Conventions of each: docs/imu-params.md.
//
// Adding a format: a writer in formats/<name>.cpp, its declaration and row
// in param_formats.cpp, the source in src/meson.build.
#pragma once

#include "imu/imu_characterisation.hpp"

#include <cstddef>
#include <string>

namespace gyrf::core::imu {

struct ParamFormat {
    const char *name;        // "kalibr", ...: the --format value
    const char *description; // one line, for help text
    const char *file_name;   // the file the tool writes it to
    // The file's text. Throws Error (state) when the characterisation has no
    // gyro axis.
    std::string (*write)(const ImuCharacterisation &c);
};

// Row i, nullptr past the last.
const ParamFormat *find_param_format(int index);
// The row named `name`, nullptr for none or NULL.
const ParamFormat *find_param_format(const char *name);

} // namespace gyrf::core::imu
