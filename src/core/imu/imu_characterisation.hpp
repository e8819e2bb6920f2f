// A static IMU recording characterised for an estimator: the record (its
// rate, stamps and provenance), every axis (axis_characterisation.hpp), the
// single-valued parameters (worst axis or mean), the inflation, and the
// warnings a parameter file carries. The parameter-file writers
// (param_formats.hpp) read nothing else.
#pragma once

#include "imu/axis_characterisation.hpp"
#include "time/stamp_figures.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gyrf::core::imu {

// The time stamps' figures (the sample grid of gyrf-time.h).
using core::StampFigures; // the stamp grid's figures (time/stamp_figures.hpp)

struct RecordInfo {
    std::string file;  // names the recording in the files' provenance
    std::string topic; // a bag's IMU topic, "" for none
    double rate_hz = 0.0;        // the data's rate
    bool rate_from_stamps = false;
    double sensor_rate_hz = 0.0; // the rate the sensor is said to run at (0: not given)
    std::optional<StampFigures> stamps;
    std::uint64_t stamps_back = 0, stamps_repeated = 0;
};

enum class Choice { worst = 0, mean = 1 }; // pinned to gyrf_imu_choice

// A single-valued field: the worst (largest) axis or the mean, with its sigma
// (the mean's: the root of the summed variances over n).
struct Chosen {
    double value = NAN, sigma = NAN;
    std::string from; // axis name, or "mean of x y z"
    bool resolved = true;
};

class ImuCharacterisation {
public:
    RecordInfo record;
    Choice choice = Choice::worst;
    double inflate = 1.0;        // every written noise value x this (>= 1)
    std::uint64_t seed = 1;      // the closed loop's
    bool closed_loop = true;
    // The flight controllers' filter steps the EKF parameter files convert
    // at (formats/ekf_discrete.hpp): PX4's EKF2_PREDICT_US, ArduPilot's main
    // loop rate (SCHED_LOOP_RATE, whose EKF3 steps are whole loops nearest
    // 12 ms); with the flag, the value came from the recording's own log.
    double px4_predict_us = 10000.0;
    double ardupilot_loop_hz = 400.0;
    bool px4_predict_from_log = false, ardupilot_loop_from_log = false;
    std::vector<AxisCharacterisation> gyro, accel; // in the order added

    // Characterises one axis of n samples at record.rate_hz and keeps it.
    // Throws Error: state (no record rate yet), as characterise_axis.
    void add_axis(const std::string &name, AxisUnit unit, const double *x, std::size_t n);
    std::size_t samples() const { return samples_; }
    double hours() const;
    std::size_t axes() const { return gyro.size() + accel.size(); }
    // Axis i in the order added (gyro and accelerometer interleaved as given).
    const AxisCharacterisation &axis(std::size_t i) const;

    // N (noise density) or K (random walk) of the gyro or accelerometer axes.
    Chosen choose(bool accelerometer, bool random_walk, Choice how) const;
    Chosen chosen(bool accelerometer, bool random_walk) const { return choose(accelerometer, random_walk, choice); }

    // The warnings, in order: the stamps (gaps, stamps back), the sensor's
    // rate against the stamps', each axis's closed loop when poor, each axis
    // whose K is not resolved.
    std::vector<std::string> warnings() const;

private:
    std::size_t samples_ = 0;
    std::vector<std::pair<bool, std::size_t>> order_; // (accelerometer, index) in the order added
};

} // namespace gyrf::core::imu
