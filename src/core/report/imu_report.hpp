// The report page of one IMU's characterisation (gyrf_imu_report,
// gyrf-imu.h; gyrf imu --report): what gyrf imu prints and more, in one
// self-contained HTML file -- the record, the warnings, the Allan plots (one
// panel per sensor), per axis the terms with their intervals and verdicts,
// the values written and every parameter file ready to copy. Every number
// names its field of the JSON summary (data-json: a path into
// imu_params.json, "axes.0.noise_density.value").
#pragma once

#include "imu/imu_characterisation.hpp"

#include <string>

namespace gyrf::core::report {

// The page; title "" gives "IMU noise report: <file name>". Throws Error
// (state) without a gyro axis, as the parameter files do.
std::string imu_report_html(const imu::ImuCharacterisation &c, const std::string &title);

// The Allan plot of one sensor's axes of c as SVG (for a unit of a lot too):
// x, y, z by their names' axes, measured solid over its band, the fitted
// model dashed, the closed loop dotted, N and K marked at 1 s and 3 s.
std::string sensor_plot_svg(const std::vector<const imu::AxisCharacterisation *> &axes, bool accelerometer,
                            const std::string &id, const std::string &title);

} // namespace gyrf::core::report
