// ArduPilot's EKF3 noise parameters as a .parm file (Mission Planner's and
// MAVProxy's "param load": '#' comments, "NAME,value" a line). The values
// are the continuous densities at EKF3's prediction step (ekf_discrete.hpp):
// EKF3 predicts every whole number of main-loop frames nearest 12 ms
// (EKF_TARGET_DT 0.012 in AP_NavEKF3_core.h; NavEKF3::InitialiseFilter,
// _framesPerPrediction = uint8_t(EKF_TARGET_DT / frameTime + 0.5)), so
// dt = that many frames of SCHED_LOOP_RATE (400 Hz on ArduCopter: 5 frames,
// 12.5 ms), or the log's own loop rate.
#include "imu/formats/ekf_discrete.hpp"
#include "imu/formats/file_text.hpp"
#include "util/number_text.hpp"

#include <cmath>

namespace gyrf::core::imu {

namespace {

// ArduPilot libraries/AP_NavEKF3/AP_NavEKF3.cpp (var_info @Range and the
// copter defaults GYRO_P_NSE_DEFAULT ... ABIAS_P_NSE_DEFAULT).
const EkfParameter kArduPilot[] = {
    {"EK3_GYRO_P_NSE", false, false, 0.015, 0.0001, 0.1, "rad/s"},
    {"EK3_ACC_P_NSE", true, false, 0.35, 0.01, 1.0, "m/s^2"},
    {"EK3_GBIAS_P_NSE", false, true, 0.001, 0.00001, 0.001, "rad/s^2"},
    {"EK3_ABIAS_P_NSE", true, true, 0.02, 0.00001, 0.02, "m/s^3"},
};

} // namespace

double ardupilot_ekf3_dt(double loop_hz)
{
    const double frame = 1.0 / loop_hz;
    const auto frames = static_cast<unsigned>(0.012 / frame + 0.5);
    return (frames == 0 ? 1 : frames) * frame;
}

std::string write_ardupilot(const ImuCharacterisation &c)
{
    require_gyro(c);
    const double dt = ardupilot_ekf3_dt(c.ardupilot_loop_hz);
    std::string t = provenance(c);
    t += "# ArduPilot EKF3 noise parameters from a static bench record, converted at the EKF3 prediction step\n# dt = " +
         general(dt, 6) + " s (whole frames of SCHED_LOOP_RATE " + general(c.ardupilot_loop_hz, 6) + " Hz" +
         (c.ardupilot_loop_from_log ? ", from the log's parameters" : ", ArduCopter's default") +
         ", nearest EKF_TARGET_DT 12 ms): p = density / sqrt(dt).\n# Conversion: docs/imu-params.md of libgyrf.\n";
    std::string lines;
    for (const EkfParameter &p : kArduPilot) {
        if (p.accelerometer && c.accel.empty()) {
            t += "# " + std::string(p.name) + ": no accelerometer in the input, not written\n";
            continue;
        }
        const EkfValue v = ekf_value(c, p, dt);
        t += ekf_comment(p, v, dt);
        lines += std::string(p.name) + "," + scientific(v.written, 6) + "\n";
    }
    return t + lines;
}

} // namespace gyrf::core::imu
