// An IMU stream over samples decoded at once (a flight log's topic: the log
// is parsed in place and one topic's samples are a small part of it), handed
// out in order. The PX4 ULog and ArduPilot DataFlash containers give theirs
// through it.
#pragma once

#include "bag/imu_stream.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core::bag {

class BufferedImuStream : public ImuStream {
public:
    // t_ns[i], gyro[3i..], accel[3i..] as ImuStream::read hands them out;
    // notes: the reading's lines. Counts the stamps that go back or repeat.
    BufferedImuStream(TopicInfo info, bool has_accel, std::vector<std::int64_t> t_ns, std::vector<double> gyro,
                      std::vector<double> accel, std::vector<std::string> notes);
    std::size_t read(std::int64_t *t_ns, double *gyro, double *accel, std::size_t capacity,
                     std::uint64_t *seq) override;
    bool has_seq() const override { return false; }
    bool has_accel() const override { return has_accel_; }
    const TopicInfo &topic() const override { return info_; }
    const ImuCounters &counters() const override { return counters_; }
    std::vector<std::string> notes() const override { return notes_; }

private:
    TopicInfo info_;
    bool has_accel_;
    std::vector<std::int64_t> ns_;
    std::vector<double> gyro_, accel_;
    std::vector<std::string> notes_;
    std::size_t at_ = 0;
    std::uint64_t out_of_order_ = 0, duplicates_ = 0;
    ImuCounters counters_;
};

} // namespace gyrf::core::bag
