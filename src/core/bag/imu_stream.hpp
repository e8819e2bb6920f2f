// What the sources read a recorded IMU through, whatever holds it: the
// samples of one topic in order (t_ns, gyro rad/s, accel m/s^2), what the
// topic is, the stamps' counters and the reading's notes. ROS bags give
// theirs through ImuReader (imu_reader.hpp), flight logs (PX4 ULog, ArduPilot
// DataFlash) through BufferedImuStream (buffered_imu_stream.hpp);
// open_imu_stream (open_bag.hpp) picks.
#pragma once

#include "bag/container.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core::bag {

struct ImuCounters {
    std::uint64_t messages = 0;
    std::uint64_t out_of_order = 0; // stamps before the previous one
    std::uint64_t duplicates = 0;   // stamps equal to the previous one
};

class ImuStream {
public:
    virtual ~ImuStream() = default;
    // Up to capacity samples: t_ns[i], gyro[3i..3i+2], accel[3i..3i+2]
    // (accel may be null; zeros where the topic has no accelerometer). 0 at
    // the end. seq (may be null): each sample's sequence number where the
    // topic has one (has_seq()). Throws Error(bad_data) naming the file and
    // where a message fails.
    virtual std::size_t read(std::int64_t *t_ns, double *gyro, double *accel, std::size_t capacity,
                             std::uint64_t *seq = nullptr) = 0;
    virtual bool has_seq() const = 0;
    virtual bool has_accel() const = 0;
    virtual const TopicInfo &topic() const = 0;
    virtual const ImuCounters &counters() const = 0;
    // What the reading found worth saying, one line each.
    virtual std::vector<std::string> notes() const = 0;
};

} // namespace gyrf::core::bag
