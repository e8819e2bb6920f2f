#include "bag/ulog_container.hpp"

#include "util/error.hpp"

#include <algorithm>
#include <cmath>

namespace gyrf::core::bag {

namespace {

// The samples of one ULog IMU topic, read at once (the log is parsed in
// place and a topic's samples are a small part of it), handed out in order.
class UlogImuStream : public ImuStream {
public:
    UlogImuStream(const UlogContainer &c, const UlogImuTopic &t, TopicInfo info) : c_(c), t_(t), info_(std::move(info))
    {
        read_ulog_imu(c.log(), t, c.path(), ns_, gyro_, accel_);
        for (std::size_t i = 1; i < ns_.size(); ++i) {
            out_of_order_ += ns_[i] < ns_[i - 1];
            duplicates_ += ns_[i] == ns_[i - 1];
        }
    }
    std::size_t read(std::int64_t *t_ns, double *gyro, double *accel, std::size_t capacity, std::uint64_t *seq) override
    {
        const std::size_t n = std::min(capacity, ns_.size() - at_);
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t k = at_ + i;
            t_ns[i] = ns_[k];
            for (int a = 0; a < 3; ++a) {
                gyro[3 * i + static_cast<std::size_t>(a)] = gyro_[3 * k + static_cast<std::size_t>(a)];
                if (accel)
                    accel[3 * i + static_cast<std::size_t>(a)] = accel_[3 * k + static_cast<std::size_t>(a)];
            }
            if (seq)
                seq[i] = k;
        }
        at_ += n;
        // The counters cover what was handed out, as a bag's do.
        counters_.messages = at_;
        if (at_ == ns_.size()) {
            counters_.out_of_order = out_of_order_;
            counters_.duplicates = duplicates_;
        }
        return n;
    }
    bool has_seq() const override { return false; }
    bool has_accel() const override { return t_.accel; }
    const TopicInfo &topic() const override { return info_; }
    const ImuCounters &counters() const override { return counters_; }
    std::vector<std::string> notes() const override
    {
        std::vector<std::string> out = c_.log().notes();
        const auto &d = c_.log().dropouts();
        if (!d.empty()) {
            std::uint64_t ms = 0;
            for (const UlogDropout &x : d)
                ms += x.duration_ms;
            out.push_back(c_.path() + ": the logger dropped data " + std::to_string(d.size()) + " times (" +
                          std::to_string(ms) + " ms in all): gaps of known length in every topic");
        }
        if (t_.subscription->name == "sensor_combined" && t_.accel)
            out.push_back(c_.path() + ": sensor_combined: each sample is stamped with its gyro's time; its "
                                      "accelerometer sample lies accelerometer_timestamp_relative from it");
        return out;
    }

private:
    const UlogContainer &c_;
    const UlogImuTopic &t_;
    TopicInfo info_;
    std::vector<std::int64_t> ns_;
    std::vector<double> gyro_, accel_;
    std::size_t at_ = 0;
    std::uint64_t out_of_order_ = 0, duplicates_ = 0;
    ImuCounters counters_;
};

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
        topics_.push_back(i);
    }
}

bool UlogContainer::parameter(const std::string &name, double &value) const
{
    const auto it = log_.parameters().find(name);
    if (it == log_.parameters().end())
        return false;
    value = it->second;
    return true;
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
    return std::make_unique<UlogImuStream>(*this, t, topics_[static_cast<std::size_t>(&t - imu_.data())]);
}

} // namespace gyrf::core::bag
