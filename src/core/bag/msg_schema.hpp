// ROS message definitions (the .msg language of ROS 1 and ROS 2), parsed from
// the text a bag embeds: the root type's fields, then each type it depends on
// in a section of its own, sections separated by a line of '=' characters and
// opened by "MSG: pkg/Type" (the layout of ROS 1's connection headers and of
// MCAP's ros1msg / ros2msg schemas). Pure code over text.
//
// The grammar followed (ROS 1 msg wiki page "msg"; ROS 2 design article
// "Interface definition"): one field per line, "TYPE NAME" with an optional
// ROS 2 default value after it; "TYPE NAME=VALUE" is a constant and takes no
// bytes; '#' starts a comment. TYPE is a primitive, "pkg/Type", "pkg/msg/Type"
// or "Type" (relative to the section's package; in ROS 1 a bare "Header" is
// std_msgs/Header), optionally followed by "[]", "[N]" or "[<=N]"; strings may
// be bounded ("string<=N").
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gyrf::core::bag {

enum class Prim : std::uint8_t {
    message, // not a primitive: a nested message (FieldDef::type)
    boolean,
    int8,
    uint8,
    int16,
    uint16,
    int32,
    uint32,
    int64,
    uint64,
    float32,
    float64,
    string,
    wstring,
    time,     // ROS 1: uint32 secs, uint32 nsecs
    duration, // ROS 1: int32 secs, int32 nsecs
};

// Bytes of one element on the wire (strings: 0, they carry a length).
int prim_size(Prim p);
bool prim_is_number(Prim p);

enum class ArrayKind : std::uint8_t { scalar, fixed, dynamic };

struct FieldDef {
    std::string name;
    Prim prim = Prim::message;
    std::string type; // full "pkg/Type" of a nested message; the primitive's name otherwise
    ArrayKind array = ArrayKind::scalar;
    std::uint32_t count = 0; // fixed: the length; dynamic: the bound (0: unbounded)
};

struct MessageDef {
    std::string name; // "pkg/Type"
    std::vector<FieldDef> fields;
};

// "pkg/msg/Type" -> "pkg/Type"; other names unchanged.
std::string normalize_type_name(const std::string &name);

// Limits on a definition, because the text comes from the file: a crafted
// one can chain thousands of types, nest them past any stack or make a walk
// over its paths exponential. Real definitions are far inside them (a
// sensor_msgs/Imu is 5 types, 4 levels, 3 KiB; large vendor types a few
// dozen types). Stated in docs/bags.md.
constexpr std::size_t kMaxDefinitionBytes = std::size_t{1} << 20; // 1 MiB of text
constexpr std::size_t kMaxTypes = 1000;                           // types defined in one text
constexpr std::size_t kMaxFields = 20000;                         // fields over all its types
constexpr int kMaxDepth = 64;                                     // levels of nested messages below the root

class MessageSchema {
public:
    // root_type: the type the text defines first ("sensor_msgs/msg/Imu").
    // Throws Error(bad_data) naming the line on a field it cannot read, on a
    // message type used but not defined in the text, on a type that contains
    // itself, and on a text beyond the limits above (saying which). Works
    // iteratively (no recursion over the text's types).
    MessageSchema(const std::string &root_type, const std::string &text);

    const MessageDef &root() const { return types_.at(root_); }
    // nullptr when the text does not define it.
    const MessageDef *find(const std::string &type) const;
    std::size_t type_count() const { return types_.size(); }

private:
    std::string root_;
    std::map<std::string, MessageDef> types_;
};

// The definitions of the standard IMU types as ROS 2 publishes them, for a
// ROS 2 SQLite bag that stores no definitions (before Iron): the text of
// "sensor_msgs/msg/Imu" or "geometry_msgs/msg/Vector3Stamped" (or their ROS 1
// names) with the types they use, or "" for any other type. Field lists from
// the ROS 2 common_interfaces and rcl_interfaces packages.
std::string builtin_definition(const std::string &type);

} // namespace gyrf::core::bag
