// Structure-aware mutation of ROS message definitions for the bag fuzz
// targets (libFuzzer's LLVMFuzzerCustomMutator): byte flips rarely turn a
// definition into the shapes that broke the readers, so these edits make them
// on purpose: chains of types hundreds deep, diamonds (a type holding two
// fields of the next, 2^depth paths), fixed and dynamic arrays of every size
// around the reading, empty types, types that contain themselves, types used
// but not defined. Test code only: the definitions and the small files
// holding them are written here, not read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace fuzz_defs {

using Rng = std::minstd_rand;

inline std::uint32_t pick(Rng &r, std::uint32_t n) { return n == 0 ? 0 : static_cast<std::uint32_t>(r() % n); }

inline std::string array_suffix(Rng &r)
{
    static const char *const kCounts[] = {"0", "1", "2", "3", "9", "1000", "65536", "2147483647", "999999999"};
    switch (pick(r, 4)) {
    case 0:
        return "";
    case 1:
        return "[]";
    case 2:
        return std::string("[<=") + kCounts[pick(r, 9)] + "]";
    default:
        return std::string("[") + kCounts[pick(r, 9)] + "]";
    }
}

inline const char *primitive(Rng &r)
{
    static const char *const kPrims[] = {"bool", "uint8", "int8", "int16", "uint16", "int32", "uint32", "int64",
                                         "uint64", "float32", "float64", "string", "time", "duration", "char", "byte"};
    return kPrims[pick(r, 16)];
}

// A definition whose root holds the reading (a header and angular_velocity)
// behind `shape`: 0 chain, 1 diamond, 2 arrays of empty types, 3 a cycle,
// 4 random nested types. ros1: the header of ROS 1 (seq, time) or ROS 2.
inline std::string generate(Rng &r, bool ros1)
{
    const std::string sep = pick(r, 2) ? "===\n" : std::string(80, '=') + "\n";
    std::string root, types;
    const unsigned shape = pick(r, 5);
    const unsigned depth = 1 + pick(r, pick(r, 4) == 0 ? 400 : 70);
    switch (shape) {
    case 0:
        root += "f/C0 chain" + array_suffix(r) + "\n";
        for (unsigned i = 0; i < depth; ++i)
            types += sep + "MSG: f/C" + std::to_string(i) + "\n" + (pick(r, 3) ? "float64 v\n" : "") + "f/C" +
                     std::to_string(i + 1) + " next" + array_suffix(r) + "\n";
        types += sep + "MSG: f/C" + std::to_string(depth) + "\n" + (pick(r, 2) ? "uint8 end\n" : "");
        break;
    case 1:
        root += "f/D0 diamond\n";
        for (unsigned i = 0; i < depth; ++i)
            types += sep + "MSG: f/D" + std::to_string(i) + "\nf/D" + std::to_string(i + 1) + " left" + array_suffix(r) +
                     "\nf/D" + std::to_string(i + 1) + " right" + array_suffix(r) + "\n";
        types += sep + "MSG: f/D" + std::to_string(depth) + "\n" + primitive(r) + " v\n";
        break;
    case 2:
        root += "f/E1" + array_suffix(r) + " e\n";
        types += sep + "MSG: f/E1\nf/E2" + array_suffix(r) + " e\n" + sep + "MSG: f/E2\nf/E3" + array_suffix(r) + " e\n" +
                 sep + "MSG: f/E3\n";
        break;
    case 3:
        root += "f/A a\n";
        types += sep + "MSG: f/A\nf/B b" + array_suffix(r) + "\n" + sep + "MSG: f/B\n" + primitive(r) + " x\nf/A" +
                 (pick(r, 2) ? "[]" : "") + " back\n";
        break;
    default: {
        const unsigned n = 1 + pick(r, 12);
        for (unsigned i = 0; i < n; ++i) {
            types += sep + "MSG: f/R" + std::to_string(i) + "\n";
            for (unsigned k = pick(r, 5); k > 0; --k) {
                if (pick(r, 2) && i + 1 < n)
                    types += "f/R" + std::to_string(i + 1 + pick(r, n - i - 1)) + array_suffix(r) + " m" + std::to_string(k) + "\n";
                else
                    types += std::string(primitive(r)) + array_suffix(r) + " p" + std::to_string(k) + "\n";
            }
        }
        root += "f/R0 r" + array_suffix(r) + "\n";
        if (pick(r, 8) == 0)
            root += "f/Missing gone\n";
    }
    }
    const std::string header = ros1 ? sep + "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n"
                                    : sep + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + sep +
                                          "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
    std::string before = root, after;
    if (pick(r, 3) == 0)
        std::swap(before, after); // the crafted part after the reading
    return before + "std_msgs/Header header\ngeometry_msgs/Vector3 angular_velocity\n" + after +
           (pick(r, 2) ? "geometry_msgs/Vector3 linear_acceleration\n" : "") + header + sep +
           "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n" + types;
}

// A structural edit of an existing definition: a field made an array, a
// section repeated, a type renamed to one not defined, a line dropped.
inline std::string edit(Rng &r, std::string text)
{
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t nl = text.find('\n', start);
        lines.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
        start = nl == std::string::npos ? text.size() : nl + 1;
    }
    if (lines.empty())
        return text;
    std::string &l = lines[pick(r, static_cast<std::uint32_t>(lines.size()))];
    switch (pick(r, 5)) {
    case 0:
        if (const std::size_t sp = l.find(' '); sp != std::string::npos && l.find('[') == std::string::npos)
            l.insert(sp, array_suffix(r));
        break;
    case 1:
        lines.insert(lines.begin() + pick(r, static_cast<std::uint32_t>(lines.size())), l);
        break;
    case 2:
        if (const std::size_t slash = l.find('/'); slash != std::string::npos)
            l.insert(slash + 1, "X");
        break;
    case 3:
        l.clear();
        break;
    default:
        l = std::string(primitive(r)) + array_suffix(r) + " extra";
    }
    std::string out;
    for (const std::string &s : lines)
        out += s + "\n";
    return out;
}

// ---- small files around a definition ----------------------------------------

inline void put_u16(std::string &b, std::uint16_t v) { b.append(reinterpret_cast<const char *>(&v), 2); }
inline void put_u32(std::string &b, std::uint32_t v) { b.append(reinterpret_cast<const char *>(&v), 4); }
inline void put_u64(std::string &b, std::uint64_t v) { b.append(reinterpret_cast<const char *>(&v), 8); }
inline void put_str(std::string &b, const std::string &s)
{
    put_u32(b, static_cast<std::uint32_t>(s.size()));
    b += s;
}

// Random payloads: mostly zeros (empty arrays, short strings), sometimes noise.
inline std::string payload(Rng &r, bool cdr)
{
    std::string p = cdr ? std::string("\x00\x01\x00\x00", 4) : std::string();
    const unsigned n = pick(r, 3) == 0 ? pick(r, 4096) : 16 + pick(r, 200);
    for (unsigned i = 0; i < n; ++i)
        p += pick(r, 4) ? '\0' : static_cast<char>(r());
    return p;
}

// An MCAP file (specification: mcap.dev/spec): header, one schema, one
// channel, messages, data end, footer; no summary, CRCs 0 ("not computed").
inline std::string mcap_file(Rng &r, const std::string &definition)
{
    const bool ros1 = pick(r, 2) == 0;
    auto record = [](std::string &out, std::uint8_t op, const std::string &content) {
        out += static_cast<char>(op);
        put_u64(out, content.size());
        out += content;
    };
    std::string f("\x89MCAP0\r\n", 8), c;
    put_str(c, "ros2");
    put_str(c, "fuzz");
    record(f, 0x01, c);
    c.clear();
    put_u16(c, 1);
    put_str(c, "f/msg/Root");
    put_str(c, ros1 ? "ros1msg" : "ros2msg");
    put_str(c, definition);
    record(f, 0x03, c);
    c.clear();
    put_u16(c, 1);
    put_u16(c, 1);
    put_str(c, "/imu");
    put_str(c, ros1 ? "ros1" : "cdr");
    put_u32(c, 0);
    record(f, 0x04, c);
    for (unsigned i = 1 + pick(r, 4); i > 0; --i) {
        c.clear();
        put_u16(c, 1);
        put_u32(c, i);
        put_u64(c, 1000000000ull * (10 + i));
        put_u64(c, 0);
        c += payload(r, !ros1);
        record(f, 0x05, c);
    }
    c.clear();
    put_u32(c, 0);
    record(f, 0x0F, c);
    c.clear();
    put_u64(c, 0);
    put_u64(c, 0);
    put_u32(c, 0);
    record(f, 0x02, c);
    return f + std::string("\x89MCAP0\r\n", 8);
}

// A ROS 1 bag (ROS wiki "Bags/Format/2.0"), unindexed: the bag header, one
// connection, message data records outside chunks.
inline std::string rosbag1_file(Rng &r, const std::string &definition)
{
    auto field = [](std::string &h, const std::string &name, const std::string &value) {
        put_u32(h, static_cast<std::uint32_t>(name.size() + 1 + value.size()));
        h += name + "=" + value;
    };
    auto record = [](std::string &out, const std::string &header, const std::string &data) {
        put_str(out, header);
        put_str(out, data);
    };
    std::string f = "#ROSBAG V2.0\n", h, d, zero8(8, '\0'), zero4(4, '\0');
    field(h, "op", std::string(1, '\x03'));
    field(h, "index_pos", zero8);
    field(h, "conn_count", zero4);
    field(h, "chunk_count", zero4);
    record(f, h, std::string(16, ' '));
    h.clear();
    field(h, "op", std::string(1, '\x07'));
    field(h, "conn", zero4);
    field(h, "topic", "/imu");
    field(d, "topic", "/imu");
    field(d, "type", "f/Root");
    field(d, "md5sum", std::string(32, '0'));
    field(d, "message_definition", definition);
    record(f, h, d);
    for (unsigned i = 1 + pick(r, 4); i > 0; --i) {
        h.clear();
        field(h, "op", std::string(1, '\x02'));
        field(h, "conn", zero4);
        std::string t;
        put_u32(t, 10 + i);
        put_u32(t, 0);
        field(h, "time", t);
        record(f, h, payload(r, false));
    }
    return f;
}

// The custom mutator of a file target: six times in ten libFuzzer's byte
// mutation (mutate), else a small file made by make_file(rng, definition)
// around a generated and edited definition (ROS 1's when ros1_only, else
// either).
template <class Mutate, class MakeFile>
std::size_t mutate_file(std::uint8_t *data, std::size_t size, std::size_t max_size, unsigned seed, bool ros1_only,
                        Mutate mutate, MakeFile make_file)
{
    Rng r(seed);
    if (pick(r, 10) < 6)
        return mutate(data, size, max_size);
    const bool ros1 = ros1_only || pick(r, 2) == 0;
    std::string def = generate(r, ros1);
    for (unsigned k = pick(r, 3); k > 0; --k)
        def = edit(r, def);
    const std::string file = make_file(r, def);
    if (file.size() > max_size)
        return mutate(data, size, max_size);
    std::memcpy(data, file.data(), file.size());
    return file.size();
}

} // namespace fuzz_defs
