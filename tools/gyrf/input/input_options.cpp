// read_input(): the common input options (input.hpp) applied to a recording.
#include "common.hpp"
#include "input.hpp"
#include "bag_input.hpp"

#include <sstream>

namespace gyrf_tool {

namespace {

std::size_t count_list(const std::string &spec)
{
    std::size_t n = 1;
    for (char c : spec)
        n += c == ',';
    return n;
}

} // namespace

Recording read_input(const InputOptions &in, double scale)
{
    const BagChoice bag{in.topic, in.field};
    if (in.file == "-" || !is_bag_path(in.file)) {
        TextChoice choice;
        choice.columns = in.column;
        choice.time_column = in.time_column;
        choice.accel_columns = in.accel_column;
        choice.scale = scale;
        choice.accel_scale = in.accel_column.empty() ? 1.0 : parse_scale(in.accel_scale);
        choice.regular_file_only = in.regular_file_only;
        return read_text(in.file, choice);
    }
    if (in.accel_column.empty())
        return read_recording(in.file, in.column, in.time_column, scale, bag);
    const double accel_scale = parse_scale(in.accel_scale);
    const std::size_t gyro_axes = in.column.empty() ? 0 : count_list(in.column);
    const std::string all = in.column.empty() ? in.accel_column : in.column + "," + in.accel_column;
    Recording rec = read_recording(in.file, all, in.time_column, 1.0, bag);
    for (std::size_t k = 0; k < rec.axes.size(); ++k) {
        Series &s = rec.axes[k];
        const double f = k < gyro_axes ? scale : accel_scale;
        if (f != 1.0)
            for (double &v : s.values)
                v *= f;
        if (k >= gyro_axes)
            s.unit = "m/s^2";
    }
    return rec;
}

} // namespace gyrf_tool
