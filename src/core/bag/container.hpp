// What every bag format offers the IMU reader: its topics, each with its
// type, wire format and embedded definition, and a pull cursor over one
// topic's serialized messages. MCAP (mcap.hpp) and ROS 1 bags (rosbag1.hpp)
// parse a file's bytes in memory; ROS 2 SQLite bags (rosbag2_sqlite.hpp) go
// through libsqlite3.
#pragma once

#include "bag/msg_decode.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace gyrf::core::bag {

class ImuStream; // imu_stream.hpp

struct TopicInfo {
    std::string name;       // "/imu/data"
    std::string type;       // "sensor_msgs/msg/Imu", as the bag spells it
    WireFormat format = WireFormat::cdr;
    std::string message_encoding; // "cdr", "ros1" (others cannot be decoded)
    std::string schema_encoding;  // "ros2msg", "ros1msg"; "" when the bag stores none
    std::string definition; // the .msg text with its dependencies; "" when the bag has none
    std::uint64_t messages = 0;
    std::int64_t first_ns = 0, last_ns = 0; // receive (log) times; 0, 0 when not known without a scan
    std::uint32_t device_id = 0; // a flight log's sensor id (PX4 device_id, ArduPilot INS_*_ID); 0: none
};

// One serialized message; data is valid until the cursor's next call.
struct RawMessage {
    const std::uint8_t *data = nullptr;
    std::size_t size = 0;
    std::int64_t log_time_ns = 0; // the bag's receive time
    std::uint64_t index = 0;      // 0-based among the topic's messages, in the cursor's order
    std::string where() const;    // "message N"
};

class MessageCursor {
public:
    virtual ~MessageCursor() = default;
    // The next message of the topic; false at the end. Throws Error(bad_data)
    // naming the file and offset (a truncated record, a chunk whose CRC fails,
    // a chunk that does not decompress), Error(unsupported) for a codec this
    // build lacks.
    virtual bool next(RawMessage &out) = 0;
    // Where the last message came from, for error messages ("chunk at offset 123").
    virtual std::string position() const = 0;
    // What the walk found its index contradicting (a chunk the index said
    // held none of the topic's messages, read after all), one line each.
    const std::vector<std::string> &notes() const { return notes_; }

protected:
    std::vector<std::string> notes_;
};

class Container {
public:
    virtual ~Container() = default;
    virtual const char *format_name() const = 0; // "MCAP", "ROS 1 bag", "ROS 2 SQLite bag"
    virtual const std::string &path() const = 0;
    // Every topic, in the bag's order; counts are exact.
    virtual const std::vector<TopicInfo> &topics() = 0;
    // Messages of one topic (one of topics()), in file order.
    virtual std::unique_ptr<MessageCursor> messages(const std::string &topic) = 0;
    // A container whose messages are not ROS messages (a PX4 ULog) hands out
    // its IMU samples itself; nullptr: read them through ImuReader.
    // (The default, in open_bag.cpp, returns nullptr.)
    virtual std::unique_ptr<ImuStream> own_imu_stream(const std::string &topic);
    // A flight log's parameter as it first holds it; false when none (a ROS
    // bag holds no parameters).
    virtual bool parameter(const std::string &name, double &value) const
    {
        (void)name, (void)value;
        return false;
    }
};

// A flight log's parameter from its table (Container::parameter of the ULog
// and DataFlash containers): false when the table has no such name.
inline bool find_parameter(const std::map<std::string, double> &table, const std::string &name, double &value)
{
    const auto it = table.find(name);
    if (it == table.end())
        return false;
    value = it->second;
    return true;
}

} // namespace gyrf::core::bag
