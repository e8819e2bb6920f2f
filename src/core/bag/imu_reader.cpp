#include "bag/imu_reader.hpp"

#include "util/error.hpp"

namespace gyrf::core::bag {

namespace {

bool is_imu_type(const std::string &type) { return normalize_type_name(type) == "sensor_msgs/Imu"; }

std::string definition_of(const TopicInfo &t)
{
    if (!t.definition.empty())
        return t.definition;
    return builtin_definition(t.type);
}

} // namespace

bool holds_imu(const TopicInfo &t)
{
    if (t.message_encoding == "ulog" || t.message_encoding == "dataflash") // flight logs list their IMU topics alone
        return true;
    if (t.message_encoding != "cdr" && t.message_encoding != "ros1")
        return false;
    const std::string def = definition_of(t);
    if (def.empty())
        return false;
    try {
        const MessageSchema schema(t.type, def);
        ImuDecoder(schema, t.format, "");
        return true;
    } catch (const Error &) {
        return false;
    }
}

std::string topic_listing(Container &bag)
{
    std::string out;
    for (const TopicInfo &t : bag.topics())
        out += "\n  " + t.name + "  " + (t.type.empty() ? "(no type)" : t.type) + "  " + std::to_string(t.messages) +
               " messages";
    return out.empty() ? "\n  (no topics)" : out;
}

const TopicInfo &choose_imu_topic(Container &bag, const std::string &topic)
{
    const auto &topics = bag.topics();
    if (!topic.empty()) {
        for (const TopicInfo &t : topics)
            if (t.name == topic)
                return t;
        fail(ErrorKind::invalid_argument, bag.path() + ": no topic " + topic + "; the bag has:" + topic_listing(bag));
    }
    if (topics.empty())
        fail(ErrorKind::bad_data, bag.path() + ": an empty bag (no topics)");
    const TopicInfo *only = nullptr;
    int imu = 0;
    for (const TopicInfo &t : topics)
        if (is_imu_type(t.type)) {
            only = &t;
            ++imu;
        }
    if (imu == 1)
        return *only;
    if (imu > 1)
        fail(ErrorKind::invalid_argument,
             bag.path() + ": " + std::to_string(imu) + " sensor_msgs/Imu topics; choose one by its topic:" + topic_listing(bag));
    int usable = 0;
    for (const TopicInfo &t : topics)
        if (holds_imu(t)) {
            only = &t;
            ++usable;
        }
    if (usable == 1)
        return *only;
    // A definition that cannot be read (corrupt, beyond the limits) is the
    // likelier story than a type without a gyro: say so per topic.
    std::string faults;
    if (usable == 0)
        for (const TopicInfo &t : topics) {
            const std::string def = definition_of(t);
            if (def.empty())
                continue;
            try {
                const MessageSchema schema(t.type, def);
            } catch (const Error &e) {
                faults += "\n  " + t.name + ": " + e.what();
            }
        }
    if (!faults.empty())
        fail(ErrorKind::bad_data, bag.path() + ": no topic holds an IMU reading that can be read; these definitions are "
                                               "not:" + faults);
    fail(ErrorKind::invalid_argument,
         bag.path() + (usable == 0 ? ": no topic holds an IMU reading (sensor_msgs/Imu, Vector3Stamped or a type with an "
                                     "angular_velocity vector); name the topic and the gyro vector's field:"
                                   : ": several topics hold IMU readings; choose one by its topic:") +
             topic_listing(bag));
}

ImuReader::ImuReader(Container &bag, const std::string &topic, const std::string &field)
    : bag_(bag), topic_(choose_imu_topic(bag, topic))
{
    const std::string where = bag.path() + ": topic " + topic_.name + " (" + topic_.type + ")";
    if (topic_.message_encoding != "cdr" && topic_.message_encoding != "ros1")
        fail(ErrorKind::unsupported, where + ": message encoding \"" + topic_.message_encoding +
                                         "\" (only ROS 1 and CDR messages are decoded)");
    const std::string def = definition_of(topic_);
    if (def.empty())
        fail(ErrorKind::unsupported,
             where + ": unknown message type: the bag stores no definition of it" +
                 (topic_.schema_encoding.empty() || topic_.schema_encoding == "ros2msg" || topic_.schema_encoding == "ros1msg"
                      ? std::string(" (a ROS 2 bag before Iron); built in are sensor_msgs/msg/Imu and "
                                    "geometry_msgs/msg/Vector3Stamped")
                      : " in a form read here (schema encoding \"" + topic_.schema_encoding + "\")"));
    try {
        schema_ = std::make_unique<MessageSchema>(topic_.type, def);
        decoder_ = std::make_unique<ImuDecoder>(*schema_, topic_.format, field);
    } catch (const Error &e) {
        fail(e.kind(), where + ": " + e.what());
    }
    cursor_ = bag.messages(topic_.name);
    stamp_source_ = decoder_->has_stamp() ? decoder_->stamp_field() : "receive time";
}

std::size_t ImuReader::read(std::int64_t *t_ns, double *gyro, double *accel, std::size_t capacity, std::uint64_t *seq)
{
    std::size_t n = 0;
    RawMessage m;
    ImuValues v;
    while (n < capacity && !ended_) {
        if (!cursor_->next(m)) {
            ended_ = true;
            break;
        }
        try {
            decoder_->decode(m.data, m.size, v);
        } catch (const Error &e) {
            fail(e.kind(), bag_.path() + ": " + topic_.name + " message " + std::to_string(m.index) + " (" +
                               cursor_->position() + "): " + e.what());
        }
        if (!decided_) {
            use_header_ = decoder_->has_stamp() && v.stamp_ns != 0;
            if (!use_header_)
                stamp_source_ = decoder_->has_stamp() ? "receive time (the header stamps are zero)" : "receive time";
            decided_ = true;
        }
        const std::int64_t t = use_header_ ? v.stamp_ns : m.log_time_ns;
        if (counters_.messages > 0) {
            if (t < last_ns_)
                ++counters_.out_of_order;
            else if (t == last_ns_)
                ++counters_.duplicates;
        }
        last_ns_ = t;
        ++counters_.messages;
        t_ns[n] = t;
        if (seq)
            seq[n] = v.seq;
        for (int a = 0; a < 3; ++a) {
            gyro[3 * n + static_cast<std::size_t>(a)] = v.gyro[a];
            if (accel)
                accel[3 * n + static_cast<std::size_t>(a)] = v.accel[a];
        }
        ++n;
    }
    return n;
}

std::vector<std::string> ImuReader::notes() const
{
    std::vector<std::string> out;
    for (const std::string &n : cursor_->notes())
        out.push_back(bag_.path() + ": " + n);
    if (ended_ && counters_.messages != topic_.messages)
        out.push_back(bag_.path() + ": the bag's " + (std::string(bag_.format_name()) == "MCAP" ? "summary" : "index") +
                      " says " + std::to_string(topic_.messages) + " messages on " + topic_.name + ", " +
                      std::to_string(counters_.messages) + " were read");
    return out;
}

} // namespace gyrf::core::bag
