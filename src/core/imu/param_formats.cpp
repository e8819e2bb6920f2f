#include "imu/param_formats.hpp"

#include "util/error.hpp"
#include "util/name_table.hpp"

namespace gyrf::core::imu {

// The writers, one file each under formats/.
std::string write_kalibr(const ImuCharacterisation &c);
std::string write_openvins(const ImuCharacterisation &c);
std::string write_vins(const ImuCharacterisation &c);
std::string write_matlab(const ImuCharacterisation &c);
std::string write_json_summary(const ImuCharacterisation &c);
std::string write_orbslam3(const ImuCharacterisation &c);
std::string write_basalt(const ImuCharacterisation &c);
std::string write_px4(const ImuCharacterisation &c);
std::string write_ardupilot(const ImuCharacterisation &c);

namespace {

const ParamFormat kParamFormats[] = {
    {"kalibr", "Kalibr imu.yaml: continuous-time densities and random walks, update_rate", "imu.yaml", write_kalibr},
    {"openvins", "OpenVINS kalibr_imu_chain.yaml (OpenCV FileStorage): imu0 with Kalibr's fields and T_i_b",
     "kalibr_imu_chain.yaml", write_openvins},
    {"vins", "VINS-Mono/Fusion: per-sample acc_n, acc_w, gyr_n, gyr_w at the record's rate", "vins_imu.yaml", write_vins},
    {"matlab", "MATLAB imuSensor: gyroparams/accelparams per axis (NoiseDensity, BiasInstability, RandomWalk)",
     "imu_params.m", write_matlab},
    {"json", "Everything: per-axis terms with intervals, Allan curves, fit, closed loop, record verdict",
     "imu_params.json", write_json_summary},
    {"orbslam3", "ORB-SLAM3 settings (OpenCV FileStorage): IMU.NoiseGyro, NoiseAcc, GyroWalk, AccWalk, Frequency",
     "orbslam3_imu.yaml", write_orbslam3},
    {"basalt", "Basalt calibration JSON: per-axis gyro/accel noise and bias std, imu_update_rate", "basalt_imu.json",
     write_basalt},
    {"px4", "PX4 EKF2 parameter file (QGroundControl): EKF2_GYR_NOISE, ACC_NOISE, GYR_B_NOISE, ACC_B_NOISE at the EKF2 step",
     "px4_ekf2.params", write_px4},
    {"ardupilot", "ArduPilot EKF3 .parm: EK3_GYRO_P_NSE, ACC_P_NSE, GBIAS_P_NSE, ABIAS_P_NSE at the EKF3 step",
     "ardupilot_ek3.parm", write_ardupilot},
};

} // namespace

const ParamFormat *find_param_format(int index)
{
    return row_of_value(kParamFormats, index);
}

const ParamFormat *find_param_format(const char *name)
{
    return row_of_name(kParamFormats, name);
}

} // namespace gyrf::core::imu
