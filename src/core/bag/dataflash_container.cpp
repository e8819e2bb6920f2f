#include "bag/dataflash_container.hpp"

#include "bag/buffered_imu_stream.hpp"
#include "util/error.hpp"

namespace gyrf::core::bag {

DataflashContainer::DataflashContainer(ByteSpan bytes, const std::string &path)
    : path_(path), log_(bytes, path), imu_(dataflash_imu_topics(log_))
{
    for (const DataflashImuTopic &t : imu_) {
        TopicInfo i;
        i.name = t.name;
        i.type = "ardupilot/" + t.format->name + (t.accel_format ? "+" + t.accel_format->name : "");
        i.message_encoding = "dataflash";
        i.messages = t.samples;
        i.first_ns = static_cast<std::int64_t>(t.first_us) * 1000;
        i.last_ns = static_cast<std::int64_t>(t.last_us) * 1000;
        i.device_id = t.device_id;
        topics_.push_back(i);
    }
}

bool DataflashContainer::parameter(const std::string &name, double &value) const
{
    return find_parameter(log_.parameters(), name, value);
}

std::unique_ptr<MessageCursor> DataflashContainer::messages(const std::string &)
{
    fail(ErrorKind::unsupported, path_ + ": a DataFlash log's topics are read as IMU samples, not as ROS messages");
}

std::unique_ptr<ImuStream> DataflashContainer::own_imu_stream(const std::string &topic)
{
    if (imu_.empty())
        fail(ErrorKind::bad_data, path_ + ": a DataFlash log without IMU messages (IMU, GYR, ACC, or the batch "
                                          "sampler's ISBH/ISBD)");
    std::string name = topic;
    if (name.empty()) {
        for (const DataflashImuTopic &t : imu_)
            if (t.name == "IMU")
                name = t.name;
        if (name.empty() && imu_.size() == 1)
            name = imu_.front().name;
        if (name.empty())
            find_dataflash_imu_topic(imu_, "(none given)", path_); // lists them
    }
    const DataflashImuTopic &t = find_dataflash_imu_topic(imu_, name, path_);
    std::vector<std::int64_t> ns;
    std::vector<double> gyro, accel;
    std::vector<std::string> notes = log_.notes();
    read_dataflash_imu(log_, t, path_, ns, gyro, accel, notes);
    if (t.kind == DataflashImuKind::isb_gyro || t.kind == DataflashImuKind::isb_accel)
        notes.push_back(path_ + ": " + t.name + ": the batch sampler logs one sensor's batch at a time: bursts of "
                                                "samples with gaps between them");
    return std::make_unique<BufferedImuStream>(topics_[static_cast<std::size_t>(&t - imu_.data())], t.accel,
                                               std::move(ns), std::move(gyro), std::move(accel), std::move(notes));
}

} // namespace gyrf::core::bag
