// An ArduPilot DataFlash log as the sources see a bag: its IMU topics
// (dataflash_imu.hpp) listed as topics ("IMU", "GYR/1", "ISB_GYR", type
// "ardupilot/IMU", encoding "dataflash"), and its own IMU stream (a log's
// messages are not ROS messages). The default topic is IMU (every ArduPilot
// log has it), else the only IMU topic. The stream's notes: what the parse
// noticed (a cut, skipped bytes), what the topic's reading found, and for a
// batch sampler topic that it is bursts.
#pragma once

#include "bag/container.hpp"
#include "bag/dataflash.hpp"
#include "bag/dataflash_imu.hpp"
#include "bag/imu_stream.hpp"

#include <memory>
#include <string>
#include <vector>

namespace gyrf::core::bag {

class DataflashContainer : public Container {
public:
    // bytes must outlive the container (the mapped file of open_bag).
    // Throws as DataflashLog.
    DataflashContainer(ByteSpan bytes, const std::string &path);
    const char *format_name() const override { return "ArduPilot DataFlash log"; }
    const std::string &path() const override { return path_; }
    const std::vector<TopicInfo> &topics() override { return topics_; }
    // Error(unsupported): a DataFlash log's topics are read through own_imu_stream.
    std::unique_ptr<MessageCursor> messages(const std::string &topic) override;
    std::unique_ptr<ImuStream> own_imu_stream(const std::string &topic) override;
    // PARM, as first logged ("SCHED_LOOP_RATE").
    bool parameter(const std::string &name, double &value) const override;

    const DataflashLog &log() const { return log_; }
    const std::vector<DataflashImuTopic> &imu_topics() const { return imu_; }

private:
    std::string path_;
    DataflashLog log_;
    std::vector<DataflashImuTopic> imu_;
    std::vector<TopicInfo> topics_;
};

} // namespace gyrf::core::bag
