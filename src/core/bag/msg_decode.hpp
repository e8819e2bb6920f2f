// Generic decoding of IMU readings from serialized ROS messages, driven by
// the message's own definition (msg_schema.hpp): a sensor_msgs/Imu, a
// geometry_msgs/Vector3Stamped, or any vendor type that contains them, with no
// generated code. Pure code over bytes.
//
// Which fields are read (ImuFieldChoice):
//  - auto: the first message (breadth-first, outside arrays) with a field
//    angular_velocity of a vector type (numeric x, y, z); the gyro is that
//    field, the accelerometer its sibling linear_acceleration when present;
//    failing that, a root with a vector field named "vector" (Vector3Stamped).
//  - a path ("imu.angular_velocity", or "imu" for a message holding one): the
//    named vector is the gyro, its sibling linear_acceleration the
//    accelerometer.
// The stamp is the "header" (a std_msgs/Header) of the vector's parent, else
// of the nearest ancestor that has one; none: the caller falls back to the
// bag's receive time.
//
// Wire formats: ROS 1 serialization (packed little-endian; strings and
// variable arrays carry a uint32 length) and CDR as ROS 2 writes it
// (encapsulation CDR_LE or CDR_BE: 4-byte header, then each primitive aligned
// to its size relative to the payload, sequences and strings with a uint32
// count, strings with their NUL; OMG CDR / DDS-XTypes 1.3 section 7.4, XCDR1).
#pragma once

#include "bag/msg_schema.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core::bag {

enum class WireFormat { ros1, cdr };

struct ImuValues {
    double gyro[3];
    double accel[3];
    std::int64_t stamp_ns; // header stamp (sec * 1e9 + nsec); meaningful when the decoder has_stamp()
    std::uint64_t seq;     // header.seq (ROS 1's std_msgs/Header); meaningful when the decoder has_seq()
};

class ImuDecoder {
public:
    // field: "" for the automatic choice, else a dotted path. Throws
    // Error(bad_data) saying what the type lacks (no vector found, a path
    // that names no field or not a vector, a variable-length field of a kind
    // it cannot skip before the fields read).
    ImuDecoder(const MessageSchema &schema, WireFormat format, const std::string &field);

    // Throws Error(bad_data) "truncated message (...)" or "bad CDR header"
    // for a payload that does not hold the fields (the caller adds where).
    void decode(const std::uint8_t *data, std::size_t size, ImuValues &out) const;

    bool has_accel() const { return has_accel_; }
    bool has_stamp() const { return has_stamp_; }
    bool has_seq() const { return has_seq_; }
    const std::string &gyro_field() const { return gyro_path_; }   // "angular_velocity", "imu.angular_velocity"
    const std::string &accel_field() const { return accel_path_; } // "" without one
    const std::string &stamp_field() const { return stamp_path_; } // "header.stamp" or ""

    // One step of the decoding program (public for the implementation's helpers).
    struct Op {
        Prim prim;
        ArrayKind array;
        std::uint32_t count; // fixed length, or dynamic bound (0: none)
        std::int32_t sub;    // message elements: index of their program; -1 otherwise
        std::int8_t slot;    // -1: skipped; 0..2 gyro, 3..5 accel, 6 stamp sec, 7 stamp nsec, 8 ROS 1 time, 9 seq
    };
    // The programs ([0]: the root's, cut after its last read field) and the
    // fewest bytes each takes on the wire (never 0: types of no bytes are
    // dropped), which bounds the work per message (docs/bags.md).
    struct Programs {
        std::vector<std::vector<Op>> ops;
        std::vector<std::uint64_t> min_size;
    };

private:
    static void merge_skips(std::vector<Op> &program);

    Programs programs_;
    WireFormat format_;
    bool has_accel_ = false, has_stamp_ = false, has_seq_ = false;
    std::string gyro_path_, accel_path_, stamp_path_;
};

} // namespace gyrf::core::bag
