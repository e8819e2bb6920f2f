// ORB-SLAM3's IMU settings. Settings::readIMU (src/Settings.cc) reads
// IMU.NoiseGyro, IMU.NoiseAcc, IMU.GyroWalk, IMU.AccWalk and IMU.Frequency
// with OpenCV's FileStorage as reals (readParameter<float> refuses a node
// that is not isReal(), so the rate is written "200.0", never "200"), and
// Tracking::newParameterLoader discretises them as IMU::Calib(Tbc, Ng sf,
// Na sf, Ngw / sf, Naw / sf), sf = sqrt(Frequency): the file holds
// continuous-time densities (rad/s/sqrt(Hz), m/s^2/sqrt(Hz)) and random walks
// (rad/s^2/sqrt(Hz), m/s^3/sqrt(Hz)), Kalibr's quantities. ORB-SLAM3 also
// wants IMU.T_b_c1, the camera-IMU extrinsic, which a static IMU record cannot
// give: the lines go into the settings file that holds it.
#include "imu/formats/file_text.hpp"
#include "util/number_text.hpp"

namespace gyrf::core::imu {

std::string write_orbslam3(const ImuCharacterisation &c)
{
    require_gyro(c);
    const double x = c.inflate;
    std::string t = "%YAML:1.0\n" + provenance(c);
    t += "# Merge these lines into your ORB-SLAM3 settings file; it must also give IMU.T_b_c1 (camera to IMU),\n"
         "# which a static record cannot. Continuous-time values: ORB-SLAM3 scales them by sqrt(IMU.Frequency).\n";
    auto field = [&](const char *key, const Chosen &v, const char *unit) {
        t += std::string(key) + ": " + scientific(v.value * x) + "  # " + unit + "; " + v.from + "; " +
             interval_comment(v, x) + "\n";
    };
    field("IMU.NoiseGyro", c.chosen(false, false), "rad/s/sqrt(Hz)");
    field("IMU.GyroWalk", c.chosen(false, true), "rad/s^2/sqrt(Hz)");
    if (!c.accel.empty()) {
        field("IMU.NoiseAcc", c.chosen(true, false), "m/s^2/sqrt(Hz)");
        field("IMU.AccWalk", c.chosen(true, true), "m/s^3/sqrt(Hz)");
    } else {
        t += "# no accelerometer in the input: IMU.NoiseAcc and IMU.AccWalk are not written (ORB-SLAM3 needs them)\n";
    }
    std::string rate = rate_text(c);
    if (rate.find_first_of(".en") == std::string::npos)
        rate += ".0"; // a real for FileStorage, not an integer
    t += "IMU.Frequency: " + rate + "  # Hz\n";
    return t;
}

} // namespace gyrf::core::imu
