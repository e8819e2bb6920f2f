// PX4's EKF2 noise parameters as a QGroundControl parameter file (the file
// "Tools > Load from file" reads: '#' comment lines, then one parameter a line,
// "vehicle-id<TAB>component-id<TAB>NAME<TAB>value<TAB>type", type 9 for a
// float32; QGroundControl ParameterManager::loadFromStream). The values are
// the continuous densities at EKF2's prediction step (ekf_discrete.hpp):
// dt = EKF2_PREDICT_US, 10000 us by default (src/modules/ekf2/module.yaml),
// or the log's own value.
#include "imu/formats/ekf_discrete.hpp"
#include "imu/formats/file_text.hpp"
#include "util/number_text.hpp"

namespace gyrf::core::imu {

namespace {

// PX4 src/modules/ekf2/module.yaml: default, min, max of each.
const EkfParameter kPx4[] = {
    {"EKF2_GYR_NOISE", false, false, 0.015, 0.0001, 0.1, "rad/s"},
    {"EKF2_ACC_NOISE", true, false, 0.35, 0.01, 1.0, "m/s^2"},
    {"EKF2_GYR_B_NOISE", false, true, 0.001, 0.0, 0.01, "rad/s^2"},
    {"EKF2_ACC_B_NOISE", true, true, 0.003, 0.0, 0.01, "m/s^3"},
};

} // namespace

std::string write_px4(const ImuCharacterisation &c)
{
    require_gyro(c);
    const double dt = c.px4_predict_us * 1e-6;
    std::string t = "# Onboard parameters for Vehicle 1\n#\n" + provenance(c);
    t += "# PX4 EKF2 noise parameters from a static bench record, converted at the EKF2 prediction step\n# dt = " +
         general(c.px4_predict_us, 6) + " us (EKF2_PREDICT_US" +
         (c.px4_predict_from_log ? ", from the log's parameters" : ", PX4's default") +
         "): p = density / sqrt(dt). Conversion: docs/imu-params.md of libgyrf.\n#\n";
    std::string lines;
    for (const EkfParameter &p : kPx4) {
        if (p.accelerometer && c.accel.empty()) {
            t += "# " + std::string(p.name) + ": no accelerometer in the input, not written\n";
            continue;
        }
        const EkfValue v = ekf_value(c, p, dt);
        t += ekf_comment(p, v, dt);
        lines += "1\t1\t" + std::string(p.name) + "\t" + scientific(v.written, 6) + "\t9\n";
    }
    return t + "#\n# Vehicle-Id Component-Id Name Value Type\n" + lines;
}

} // namespace gyrf::core::imu
