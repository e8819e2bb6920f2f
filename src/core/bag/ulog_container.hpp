// A PX4 ULog as the sources see a bag: its IMU topics (ulog_imu.hpp) listed
// as topics ("sensor_combined", "sensor_gyro/1", type "px4/sensor_gyro",
// encoding "ulog"), and its own IMU stream (a ULog's messages are not ROS
// messages: the container hands out the topic's samples itself). The
// default topic is sensor_combined (every PX4 log has it), else the only IMU
// topic. The stream's notes: what the parse noticed (a cut), the log's
// dropouts, and sensor_combined's accelerometer stamps.
#pragma once

#include "bag/container.hpp"
#include "bag/imu_stream.hpp"
#include "bag/ulog.hpp"
#include "bag/ulog_imu.hpp"

#include <memory>
#include <string>
#include <vector>

namespace gyrf::core::bag {

class UlogContainer : public Container {
public:
    // bytes must outlive the container (the mapped file of open_bag).
    // Throws as UlogLog.
    UlogContainer(ByteSpan bytes, const std::string &path);
    const char *format_name() const override { return "PX4 ULog"; }
    const std::string &path() const override { return path_; }
    const std::vector<TopicInfo> &topics() override { return topics_; }
    // Error(unsupported): a ULog's topics are read through own_imu_stream.
    std::unique_ptr<MessageCursor> messages(const std::string &topic) override;
    std::unique_ptr<ImuStream> own_imu_stream(const std::string &topic) override;
    bool parameter(const std::string &name, double &value) const override;

    const UlogLog &log() const { return log_; }
    const std::vector<UlogImuTopic> &imu_topics() const { return imu_; }

private:
    std::string path_;
    UlogLog log_;
    std::vector<UlogImuTopic> imu_;
    std::vector<TopicInfo> topics_;
};

} // namespace gyrf::core::bag
