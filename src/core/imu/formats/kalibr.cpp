// Kalibr's imu.yaml and OpenVINS's kalibr_imu_chain.yaml: continuous-time
// noise densities and bias random walks (Kalibr's IMU noise model wiki;
// OpenVINS reads the same four keys and discretises them itself).
#include "imu/formats/file_text.hpp"
#include "util/number_text.hpp"

namespace gyrf::core::imu {

namespace {

std::string kalibr_body(const ImuCharacterisation &c, const std::string &indent)
{
    std::string t;
    const double x = c.inflate;
    auto field = [&](const char *key, const Chosen &v, const char *unit, const char *what) {
        t += indent + key + ": " + scientific(v.value * x) + "  # " + unit + ", " + what + "; " + v.from + "; " +
             interval_comment(v, x) + "\n";
    };
    if (!c.accel.empty()) {
        field("accelerometer_noise_density", c.chosen(true, false), "m/s^2/sqrt(Hz)", "white noise (continuous-time)");
        field("accelerometer_random_walk", c.chosen(true, true), "m/s^3/sqrt(Hz)", "bias random walk (continuous-time)");
    } else {
        t += indent + "# no accelerometer in the input: accelerometer_noise_density and accelerometer_random_walk "
                      "are not written\n";
    }
    field("gyroscope_noise_density", c.chosen(false, false), "rad/s/sqrt(Hz)", "white noise (continuous-time)");
    field("gyroscope_random_walk", c.chosen(false, true), "rad/s^2/sqrt(Hz)", "bias random walk (continuous-time)");
    return t;
}

std::string rostopic_line(const ImuCharacterisation &c, const std::string &indent)
{
    if (c.record.topic.empty())
        return indent + "rostopic: /imu0  # not read from a bag: set your IMU topic\n";
    return indent + "rostopic: " + c.record.topic + "\n";
}

} // namespace

std::string write_kalibr(const ImuCharacterisation &c)
{
    require_gyro(c);
    std::string t = provenance(c);
    t += kalibr_body(c, "");
    t += rostopic_line(c, "");
    t += "update_rate: " + rate_text(c) + "  # Hz, the rate the densities are discretised with\n";
    return t;
}

std::string write_openvins(const ImuCharacterisation &c)
{
    require_gyro(c);
    // OpenVINS reads its kalibr_imu_chain.yaml with OpenCV's FileStorage,
    // which wants the "%YAML:1.0" first line.
    std::string t = "%YAML:1.0\n" + provenance(c) + "\nimu0:\n";
    t += "  T_i_b:\n    - [1.0, 0.0, 0.0, 0.0]\n    - [0.0, 1.0, 0.0, 0.0]\n    - [0.0, 0.0, 1.0, 0.0]\n"
         "    - [0.0, 0.0, 0.0, 1.0]\n";
    t += kalibr_body(c, "  ");
    t += rostopic_line(c, "  ");
    t += "  time_offset: 0.0\n";
    t += "  update_rate: " + rate_text(c) + "\n";
    t += "  model: \"kalibr\"\n";
    return t;
}

} // namespace gyrf::core::imu
