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
