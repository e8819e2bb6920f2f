// Basalt's IMU calibration members, in the cereal JSON of its calibration
// file (`value0`): gyro_noise_std and accel_noise_std are continuous-time
// densities (Calibration::dicrete_time_gyro_noise_std() multiplies them by
// sqrt(imu_update_rate), include/basalt/calibration/calibration.hpp);
// gyro_bias_std and accel_bias_std are continuous random walks (the bias
// residual in include/basalt/linearization/imu_block.hpp weighs a bias change
// over dt by 1 / (std sqrt(dt))). Each is a 3-vector, one value per axis: with
// three axes of a sensor they are the axes' own values (upper bounds where
// unresolved), else the single-valued choice in all three.
#include "imu/formats/file_text.hpp"

#include <nlohmann/json.hpp>

namespace gyrf::core::imu {

std::string write_basalt(const ImuCharacterisation &c)
{
    require_gyro(c);
    using nlohmann::json;
    const double x = c.inflate;
    auto vector3 = [&](bool accelerometer, bool random_walk) {
        const std::vector<AxisCharacterisation> &axes = accelerometer ? c.accel : c.gyro;
        json v = json::array();
        for (std::size_t i = 0; i < 3; ++i) {
            const double value = axes.size() == 3 ? (random_walk ? axes[i].K : axes[i].N).written()
                                                  : c.chosen(accelerometer, random_walk).value;
            v.push_back(std::isfinite(value) ? json(value * x) : json(nullptr));
        }
        return v;
    };
    json calib;
    calib["imu_update_rate"] = c.record.rate_hz;
    calib["gyro_noise_std"] = vector3(false, false);
    calib["gyro_bias_std"] = vector3(false, true);
    if (!c.accel.empty()) {
        calib["accel_noise_std"] = vector3(true, false);
        calib["accel_bias_std"] = vector3(true, true);
    }
    // JSON has no comments: the provenance goes in a member cereal skips.
    std::string about = provenance(c);
    json lines = json::array();
    for (std::size_t at = 0; at < about.size();) {
        const std::size_t end = about.find('\n', at);
        lines.push_back(about.substr(at + 2, end - at - 2));
        at = end + 1;
    }
    calib["libgyrf_provenance"] = lines;
    return json{{"value0", calib}}.dump(4, ' ', false, json::error_handler_t::replace) + "\n";
}

} // namespace gyrf::core::imu
