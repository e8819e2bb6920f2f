// IMU samples from one topic of a bag: the topic chosen (by name, or the only
// IMU topic), each message decoded through its type's definition
// (msg_decode.hpp), stamped with its header stamp (the bag's receive time
// when the type has no header, or its stamps are all zero), and checked for
// stamps that go back or repeat.
#pragma once

#include "bag/container.hpp"
#include "bag/imu_stream.hpp"

#include <memory>
#include <string>

namespace gyrf::core::bag {

// The topic to read: `topic` when given (Error(invalid_argument) listing the
// topics with their types and counts when the bag has no such topic), else
// the only sensor_msgs/Imu topic, else the only topic of any other type that
// holds an IMU reading; none or several: Error(invalid_argument) listing them.
const TopicInfo &choose_imu_topic(Container &bag, const std::string &topic);

// Whether the topic's type holds an IMU reading that the automatic field
// choice finds (and its encoding and definition can be decoded).
bool holds_imu(const TopicInfo &t);

// "  /imu/data  sensor_msgs/msg/Imu  12000 messages" lines, for messages.
std::string topic_listing(Container &bag);

class ImuReader : public ImuStream {
public:
    // field: "" or a dotted path (msg_decode.hpp). Throws Error(bad_data) for a
    // type without definition that is not a built-in one, an encoding other
    // than CDR or ROS 1, or a type holding no IMU reading.
    ImuReader(Container &bag, const std::string &topic, const std::string &field);

    // Up to capacity samples: t_ns[i], gyro[3i..3i+2], accel[3i..3i+2]
    // (accel may be null; zeros when the type has no accelerometer). 0 at
    // the end. Throws Error(bad_data) "FILE: TOPIC message N (chunk at offset
    // X): what" for a message that does not decode.
    // seq (may be null): each message's header.seq where the type has one
    // (has_seq()).
    std::size_t read(std::int64_t *t_ns, double *gyro, double *accel, std::size_t capacity,
                     std::uint64_t *seq = nullptr) override;
    bool has_seq() const override { return decoder_->has_seq(); }

    const TopicInfo &topic() const override { return topic_; }
    bool has_accel() const override { return decoder_->has_accel(); }
    // Where the stamps come from: "header.stamp" (or the field's path), or
    // "receive time" (no header, or the first header stamp was zero).
    const std::string &stamp_source() const { return stamp_source_; }
    const std::string &gyro_field() const { return decoder_->gyro_field(); }
    const std::string &accel_field() const { return decoder_->accel_field(); }
    const ImuCounters &counters() const override { return counters_; }
    // What the reading found its bag's index or summary contradicting, one
    // line each: chunks read against the index, and at the end a count of
    // messages read that differs from the one the bag states ("the bag's
    // index says 200 messages on /imu, 100 were read").
    std::vector<std::string> notes() const override;

private:
    Container &bag_;
    TopicInfo topic_;
    std::unique_ptr<MessageSchema> schema_;
    std::unique_ptr<ImuDecoder> decoder_;
    std::unique_ptr<MessageCursor> cursor_;
    std::string stamp_source_;
    bool use_header_ = false, decided_ = false;
    std::int64_t last_ns_ = 0;
    ImuCounters counters_;
    bool ended_ = false;
};

} // namespace gyrf::core::bag
