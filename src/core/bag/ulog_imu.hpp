// The IMU samples of a PX4 ULog (ulog.hpp), topic by topic and instance by
// instance, as the same channels the bag readers give (gyro_x..z rad/s,
// accel_x..z m/s^2) with stamps in ns:
//   sensor_combined      gyro_rad[3] and accelerometer_m_s2[3] at `timestamp`
//                        (the gyro's sample time; the accelerometer's differs
//                        by accelerometer_timestamp_relative, said in a note);
//   sensor_gyro/N        x, y, z at timestamp_sample (gyro only);
//   sensor_accel/N       x, y, z at timestamp_sample (accelerometer only);
//   vehicle_imu/N        delta_angle[3] / delta_angle_dt and delta_velocity[3]
//                        / delta_velocity_dt (the integrals PX4's EKF2 takes)
//                        at timestamp_sample;
//   sensor_gyro_fifo/N,  the raw FIFO samples, unpacked: sample n of a
//   sensor_accel_fifo/N  message's `samples` is x[n] * scale at
//                        timestamp_sample - (samples - 1 - n) dt (PX4 stamps a
//                        FIFO block with its newest sample: VehicleAngularVelocity::Run
//                        publishes the last filtered sample at timestamp_sample).
//   sensor_imu_fifo/N    sensor_gyro_fifo/N and sensor_accel_fifo/N of one
//                        IMU paired sample by sample (PX4 logs a chip's gyro
//                        and accelerometer FIFOs as two topics): offered when
//                        both hold the same number of samples; read only when
//                        each pair's stamps agree within half a sample period.
// Topic names: the format's name for instance 0 and "name/N" for instance N
// ("sensor_gyro/1"); "name/0" is accepted too.
#pragma once

#include "bag/ulog.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core::bag {

struct UlogImuTopic {
    std::string name;         // "sensor_combined", "sensor_gyro/1"
    const UlogSubscription *subscription = nullptr;
    const UlogSubscription *accel_subscription = nullptr; // sensor_imu_fifo's accelerometer half
    bool gyro = false, accel = false;
    bool fifo = false;
    std::uint64_t samples = 0;      // samples (a FIFO message holds several)
    std::uint64_t first_us = 0, last_us = 0; // the samples' stamps
    std::uint32_t device_id = 0;    // 0 when the topic carries none
    double rate_hz = 0.0;           // (samples - 1) / span
};

// Every IMU topic instance of the log, in the log's subscription order.
std::vector<UlogImuTopic> ulog_imu_topics(const UlogLog &log);

// The topic called name ("sensor_gyro/1"), or Error(invalid_argument)
// listing the log's IMU topics.
const UlogImuTopic &find_ulog_imu_topic(const std::vector<UlogImuTopic> &topics, const std::string &name,
                                        const std::string &file);

// The topic's samples, all at once: t_ns[i]; gyro[3i..] (zeros for an
// accelerometer-only topic); accel[3i..] (zeros for a gyro-only one).
// Throws Error(bad_data) naming the file and the message's offset for a FIFO
// message with more samples than its arrays hold or a dt that is not > 0,
// and for a pair of FIFOs whose stamps part.
void read_ulog_imu(const UlogLog &log, const UlogImuTopic &topic, const std::string &file,
                   std::vector<std::int64_t> &t_ns, std::vector<double> &gyro, std::vector<double> &accel);

} // namespace gyrf::core::bag
