#include "bag/ulog_container.hpp"

#include "bag/buffered_imu_stream.hpp"
#include "util/error.hpp"

#include <algorithm>
#include <cmath>

namespace gyrf::core::bag {

namespace {

// What a ULog reading says beside its samples: the parse's notes, the
// logger's dropouts, sensor_combined's accelerometer stamps.
std::vector<std::string> ulog_notes(const UlogContainer &c, const UlogImuTopic &t)
{
    std::vector<std::string> out = c.log().notes();
    const auto &d = c.log().dropouts();
    if (!d.empty()) {
        std::uint64_t ms = 0;
        for (const UlogDropout &x : d)
            ms += x.duration_ms;
        out.push_back(c.path() + ": the logger dropped data " + std::to_string(d.size()) + " times (" +
                      std::to_string(ms) + " ms in all): gaps of known length in every topic");
    }
    if (t.subscription->name == "sensor_combined" && t.accel)
        out.push_back(c.path() + ": sensor_combined: each sample is stamped with its gyro's time; its "
                                 "accelerometer sample lies accelerometer_timestamp_relative from it");
    return out;
}

} // namespace

UlogContainer::UlogContainer(ByteSpan bytes, const std::string &path)
    : path_(path), log_(bytes, path), imu_(ulog_imu_topics(log_))
{
    for (const UlogImuTopic &t : imu_) {
        TopicInfo i;
        i.name = t.name;
        i.type = "px4/" + t.subscription->name + (t.accel_subscription ? "+" + t.accel_subscription->name : "");
        i.message_encoding = "ulog";
        i.messages = t.samples;
        i.first_ns = static_cast<std::int64_t>(t.first_us) * 1000;
        i.last_ns = static_cast<std::int64_t>(t.last_us) * 1000;
        i.device_id = t.device_id;
        topics_.push_back(i);
    }
}

bool UlogContainer::parameter(const std::string &name, double &value) const
{
    return find_parameter(log_.parameters(), name, value);
}

std::unique_ptr<MessageCursor> UlogContainer::messages(const std::string &)
{
    fail(ErrorKind::unsupported, path_ + ": a ULog's topics are read as IMU samples, not as ROS messages");
}

std::unique_ptr<ImuStream> UlogContainer::own_imu_stream(const std::string &topic)
{
    if (imu_.empty())
        fail(ErrorKind::bad_data, path_ + ": a ULog without IMU topics (sensor_combined, sensor_gyro, sensor_accel, "
                                          "vehicle_imu, sensor_gyro_fifo, sensor_accel_fifo)");
    std::string name = topic;
    if (name.empty()) {
        for (const UlogImuTopic &t : imu_)
            if (t.name == "sensor_combined")
                name = t.name;
        if (name.empty() && imu_.size() == 1)
            name = imu_.front().name;
        if (name.empty())
            find_ulog_imu_topic(imu_, "(none given)", path_); // lists them
    }
    const UlogImuTopic &t = find_ulog_imu_topic(imu_, name, path_);
    std::vector<std::int64_t> ns;
    std::vector<double> gyro, accel;
    read_ulog_imu(log_, t, path_, ns, gyro, accel);
    return std::make_unique<BufferedImuStream>(topics_[static_cast<std::size_t>(&t - imu_.data())], t.accel,
                                               std::move(ns), std::move(gyro), std::move(accel), ulog_notes(*this, t));
}

} // namespace gyrf::core::bag
