// The bag readers against bags written by the formats' reference writers
// (tests/fixtures/bags: python3-rosbag for ROS 1, @mcap/core and
// @foxglove/rosmsg2-serialization for MCAP and ROS 2 SQLite; generator
// scripts in gen/). Every value read back must equal what the writer wrote,
// bit for bit (expected/*.csv holds each double's shortest round-trip
// decimal), every stamp to the nanosecond; corrupt copies of the bags must
// fail with the file and the offset or message named.
#include "bag/compression.hpp"
#include "bag/imu_reader.hpp"
#include "bag/msg_decode.hpp"
#include "bag/open_bag.hpp"
#include "util/error.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <unistd.h>
#include <sstream>
#include <string>
#include <vector>

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <csetjmp>

extern "C" {
#include <cmocka.h>
}

namespace bag = gyrf::core::bag;
using gyrf::core::Error;

namespace {

const std::string kDir = GYRF_BAG_DIR;

struct Row {
    long long stamp_ns, log_ns;
    double v[6];
};

std::vector<Row> expected(const std::string &name)
{
    std::ifstream in(kDir + "/expected/" + name + ".csv");
    assert_true(in.good());
    std::string line;
    std::getline(in, line); // header
    std::vector<Row> rows;
    while (std::getline(in, line)) {
        Row r{};
        char *p = line.data();
        r.stamp_ns = std::strtoll(p, &p, 10);
        r.log_ns = std::strtoll(p + 1, &p, 10);
        for (double &v : r.v)
            v = std::strtod(p + 1, &p); // correctly rounded: the writer's double exactly
        rows.push_back(r);
    }
    return rows;
}

struct Read {
    std::vector<std::int64_t> t;
    std::vector<double> gyro, accel;
    std::string stamp_source, gyro_field;
    bool has_accel = false;
    bag::ImuCounters counters;
};

Read read_all(const std::string &file, const std::string &topic, const std::string &field = "")
{
    auto b = bag::open_bag(kDir + "/" + file);
    bag::ImuReader r(*b, topic, field);
    Read out;
    std::int64_t t[37];
    double g[3 * 37], a[3 * 37];
    std::size_t n;
    while ((n = r.read(t, g, a, 37)) > 0) { // an odd block size: reads span chunk boundaries
        out.t.insert(out.t.end(), t, t + n);
        out.gyro.insert(out.gyro.end(), g, g + 3 * n);
        out.accel.insert(out.accel.end(), a, a + 3 * n);
    }
    out.stamp_source = r.stamp_source();
    out.gyro_field = r.gyro_field();
    out.has_accel = r.has_accel();
    out.counters = r.counters();
    return out;
}

void check_equal(const Read &got, const std::vector<Row> &want, bool accel, bool receive_time = false)
{
    assert_int_equal(got.t.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        if (got.t[i] != (receive_time ? want[i].log_ns : want[i].stamp_ns)) {
            std::fprintf(stderr, "sample %zu: stamp %lld, expected %lld\n", i, static_cast<long long>(got.t[i]),
                         receive_time ? want[i].log_ns : want[i].stamp_ns);
            fail();
        }
        for (int a = 0; a < 3; ++a) {
            // Bit for bit: memcmp, not a tolerance.
            assert_memory_equal(&got.gyro[3 * i + static_cast<std::size_t>(a)], &want[i].v[a], sizeof(double));
            if (accel)
                assert_memory_equal(&got.accel[3 * i + static_cast<std::size_t>(a)], &want[i].v[3 + a], sizeof(double));
        }
    }
}

void test_mcap_layouts(void **)
{
    const auto want = expected("imu_1000");
    for (const char *f : {"imu_plain.mcap", "imu_zstd.mcap", "imu_lz4.mcap", "imu_unindexed.mcap", "imu_norepeat.mcap"}) {
        const Read got = read_all(f, "");
        check_equal(got, want, true);
        assert_true(got.has_accel);
        assert_string_equal(got.stamp_source.c_str(), "header.stamp");
        assert_int_equal(got.counters.out_of_order, 0);
        assert_int_equal(got.counters.duplicates, 0);
    }
}

void test_mcap_topics(void **)
{
    auto b = bag::open_bag(kDir + "/two_imus.mcap");
    const auto &topics = b->topics();
    assert_int_equal(topics.size(), 4);
    const char *names[] = {"/imu0/data", "/imu1/data", "/gyro", "/status"};
    const std::uint64_t counts[] = {600, 300, 300, 3};
    for (std::size_t i = 0; i < 4; ++i) {
        assert_string_equal(topics[i].name.c_str(), names[i]);
        assert_int_equal(topics[i].messages, counts[i]);
    }
    // Two Imu topics: no default, and the error lists them.
    try {
        read_all("two_imus.mcap", "");
        fail();
    } catch (const Error &e) {
        assert_non_null(std::strstr(e.what(), "2 sensor_msgs/Imu topics"));
        assert_non_null(std::strstr(e.what(), "/imu1/data  sensor_msgs/msg/Imu  300 messages"));
    }
    check_equal(read_all("two_imus.mcap", "/imu0/data"), expected("two_imus.imu0"), true);
    const Read imu1 = read_all("two_imus.mcap", "/imu1/data");
    check_equal(imu1, expected("two_imus.imu1"), true);
    assert_int_equal(imu1.counters.out_of_order, 1);
    assert_int_equal(imu1.counters.duplicates, 1);
    const Read gyro = read_all("two_imus.mcap", "/gyro");
    check_equal(gyro, expected("two_imus.gyro"), false);
    assert_false(gyro.has_accel);
    assert_string_equal(gyro.gyro_field.c_str(), "vector");
    try {
        read_all("two_imus.mcap", "/nope");
        fail();
    } catch (const Error &e) {
        assert_non_null(std::strstr(e.what(), "no topic /nope; the bag has:"));
        assert_non_null(std::strstr(e.what(), "/status  std_msgs/msg/String  3 messages"));
    }
    try {
        read_all("two_imus.mcap", "/status");
        fail();
    } catch (const Error &e) {
        assert_non_null(std::strstr(e.what(), "holds no angular_velocity"));
    }
}

void test_custom_types(void **)
{
    // MCAP (CDR) and ROS 1: the Imu's own header stamp, not the outer one.
    for (const auto &[file, exp] : {std::pair{"custom.mcap", "custom.bundle"}, std::pair{"ros1_custom.bag", "ros1_custom.bundle"}}) {
        const Read got = read_all(file, "/vectornav/imu");
        check_equal(got, expected(exp), true);
        assert_string_equal(got.gyro_field.c_str(), "imu.angular_velocity");
        assert_string_equal(got.stamp_source.c_str(), "imu.header.stamp");
        // --field names the same vector, or the message holding it.
        check_equal(read_all(file, "/vectornav/imu", "imu.angular_velocity"), expected(exp), true);
        check_equal(read_all(file, "/vectornav/imu", "imu"), expected(exp), true);
        try {
            read_all(file, "/vectornav/imu", "imu.nothing");
            fail();
        } catch (const Error &e) {
            assert_non_null(std::strstr(e.what(), "no message field \"imu.nothing\""));
        }
    }
    const Read gyro = read_all("ros1_custom.bag", "/gyro");
    check_equal(gyro, expected("ros1_custom.gyro"), false);
    assert_int_equal(gyro.counters.out_of_order, 1);
    assert_int_equal(gyro.counters.duplicates, 1);
}

void test_rosbag1(void **)
{
    const auto want = expected("ros1_imu_1000");
    for (const char *f : {"imu_none.bag", "imu_bz2.bag", "imu_lz4.bag"})
        check_equal(read_all(f, ""), want, true);
    // Cut off before the index: walked chunk by chunk.
    auto b = bag::open_bag(kDir + "/ros1_unindexed.bag");
    const auto want_cut = expected("ros1_unindexed");
    assert_int_equal(b->topics().size(), 1);
    const Read got = read_all("ros1_unindexed.bag", "");
    // The chunks that reached the disk: the writer's last, open chunk is in them.
    assert_true(got.t.size() > 0 && got.t.size() <= want_cut.size());
    check_equal(got, std::vector<Row>(want_cut.begin(), want_cut.begin() + static_cast<long>(got.t.size())), true);
}

void test_rosbag2_sqlite(void **)
{
    const auto want = expected("rosbag2.imu");
    // Iron: definitions in the database, the bag split over two files.
    check_equal(read_all("rosbag2_iron", ""), want, true);
    auto b = bag::open_bag(kDir + "/rosbag2_iron");
    assert_int_equal(b->topics().size(), 2);
    assert_int_equal(b->topics()[0].messages, 800);
    // Humble: no definitions stored; the built-in Imu definition is used.
    check_equal(read_all("rosbag2_humble", ""), want, true);
    check_equal(read_all("rosbag2_humble/rosbag2_humble_0.db3", ""), want, true);
}

// A copy of a fixture with a change, in a temporary file.
std::string corrupted(const std::string &file, const std::function<void(std::string &)> &change)
{
    std::ifstream in(kDir + "/" + file, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string bytes = ss.str();
    change(bytes);
    char name[] = "/tmp/gyrf-bag-XXXXXX";
    const int fd = mkstemp(name);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
    close(fd);
    return name;
}

std::string error_of(const std::string &path, const std::string &topic = "")
{
    try {
        auto b = bag::open_bag(path);
        bag::ImuReader r(*b, topic, "");
        std::int64_t t[64];
        double g[192];
        while (r.read(t, g, nullptr, 64) > 0) {
        }
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}

void expect_error(const std::string &path, const char *needle, const std::string &topic = "")
{
    const std::string msg = error_of(path, topic);
    if (msg.find(needle) == std::string::npos || msg.find(path) == std::string::npos) {
        std::fprintf(stderr, "%s: error \"%s\" lacks \"%s\"\n", path.c_str(), msg.c_str(), needle);
        fail();
    }
}

void test_bad_input(void **)
{
    // Truncated: a record runs past the end.
    for (const char *f : {"imu_plain.mcap", "imu_unindexed.mcap", "imu_none.bag", "two_imus.mcap"}) {
        const std::string p = corrupted(f, [](std::string &b) { b.resize(b.size() * 2 / 3); });
        expect_error(p, "offset ");
        expect_error(p, "truncated", f == std::string("two_imus.mcap") ? "/imu0/data" : "");
        std::remove(p.c_str());
    }
    // A flipped byte inside an uncompressed MCAP chunk: its CRC fails.
    {
        const std::string p = corrupted("imu_plain.mcap", [](std::string &b) { b[b.size() / 3] ^= 0x40; });
        expect_error(p, "chunk CRC mismatch");
        std::remove(p.c_str());
    }
    // Unknown chunk compression (MCAP "zstd" renamed "zstx"; ROS 1 "lz4" -> "lzz").
    {
        // The first chunk's field (the data section); the summary's copy is
        // covered by the summary CRC, which a change there must fail.
        const std::string p = corrupted("imu_zstd.mcap", [](std::string &b) { b[b.find("zstd") + 3] = 'x'; });
        expect_error(p, "unknown chunk compression \"zstx\"");
        std::remove(p.c_str());
        const std::string s = corrupted("imu_zstd.mcap", [](std::string &b) { b[b.rfind("zstd") + 3] = 'x'; });
        expect_error(s, "summary CRC mismatch");
        std::remove(s.c_str());
        const std::string q = corrupted("imu_lz4.bag", [](std::string &b) {
            for (std::size_t at; (at = b.find("compression=lz4")) != std::string::npos;)
                b[at + 14] = 'z';
        });
        expect_error(q, "unknown chunk compression \"lzz\"");
        std::remove(q.c_str());
    }
    // A corrupt compressed chunk.
    {
        const std::string p = corrupted("imu_bz2.bag", [](std::string &b) { b[b.size() / 2] ^= 0x55; });
        expect_error(p, "chunk at offset");
        std::remove(p.c_str());
    }
    // Unknown message type on the chosen topic: /status is a string.
    expect_error(kDir + "/two_imus.mcap", "std_msgs/msg/String", "/status");
    // Empty bag: no bytes; and a bag with no topics.
    {
        const std::string p = corrupted("imu_plain.mcap", [](std::string &b) { b.clear(); });
        expect_error(p, "empty file");
        std::remove(p.c_str());
    }
    // Well-formed bags without topics or messages (each writer's own empty file).
    expect_error(kDir + "/empty.mcap", "an empty bag");
    expect_error(kDir + "/ros1_empty.bag", "an empty bag");
    // Not a bag at all.
    {
        const std::string p = corrupted("imu_plain.mcap", [](std::string &b) { b = "t,gx\n0,1\n"; });
        expect_error(p, "not a bag");
        std::remove(p.c_str());
    }
}

void test_definition_parser(void **)
{
    // Constants take no bytes, '#' inside a string constant is not a comment,
    // defaults after the name are ignored, bounded types read.
    const bag::MessageSchema s("pkg/msg/T", "uint8 A=1\nstring B=\"x # y\"\nint32[<=4] xs # comment\n"
                                            "string<=8 name\nfloat64 x 0.5\nfloat64 y\nfloat64 z\n");
    assert_int_equal(s.root().fields.size(), 5);
    assert_string_equal(s.root().fields[0].name.c_str(), "xs");
    assert_int_equal(static_cast<int>(s.root().fields[0].array), static_cast<int>(bag::ArrayKind::dynamic));
    assert_int_equal(s.root().fields[0].count, 4);
    try {
        bag::MessageSchema bad("pkg/T", "pkg/A a\n===\nMSG: pkg/A\nfloat64 x\npkg/B b\n===\nMSG: pkg/B\npkg/A[] back\n");
        fail();
    } catch (const Error &e) {
        assert_non_null(std::strstr(e.what(), "contains itself"));
    }
    try {
        bag::MessageSchema bad("pkg/T", "pkg/Missing m\n");
        fail();
    } catch (const Error &e) {
        assert_non_null(std::strstr(e.what(), "pkg/Missing"));
    }
}

std::string error_text(const std::function<void()> &f)
{
    try {
        f();
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}

// The limits of docs/bags.md ("Limits against hostile files"), each at its
// edge: the value itself passes, one more fails with the limit named.
void test_definition_limits(void **)
{
    const std::string vec = "===\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
    auto chain = [&](int levels) { // root -> a/C0 -> ... -> a/C{levels-1} (levels below the root)
        std::string t = "a/C0 c\ngeometry_msgs/Vector3 angular_velocity\n" + vec;
        for (int i = 0; i < levels; ++i)
            t += "===\nMSG: a/C" + std::to_string(i) + "\n" + (i + 1 < levels ? "a/C" + std::to_string(i + 1) + " c\n" : "uint8 v\n");
        return t;
    };
    // 64 levels below the root: accepted; 65: refused by the iterative walk.
    assert_string_equal(error_text([&] { bag::MessageSchema("a/Root", chain(64)); }).c_str(), "");
    assert_non_null(std::strstr(error_text([&] { bag::MessageSchema("a/Root", chain(65)); }).c_str(),
                                "nested deeper than 64 levels"));
    // 999 types besides the root pass the count; 1000 do not (the root is one).
    auto flat = [&](int types) {
        std::string t = "geometry_msgs/Vector3 angular_velocity\n" + vec;
        for (int i = 1; i < types; ++i)
            t += "===\nMSG: a/U" + std::to_string(i) + "\nuint8 v\n";
        return t;
    };
    assert_string_equal(error_text([&] { bag::MessageSchema("a/Root", flat(1000 - 1)); }).c_str(), "");
    assert_non_null(std::strstr(error_text([&] { bag::MessageSchema("a/Root", flat(1000)); }).c_str(),
                                "more than 1000 types"));
    // Text over 1 MiB.
    std::string big = "geometry_msgs/Vector3 angular_velocity\n" + vec + std::string(bag::kMaxDefinitionBytes, '#');
    assert_non_null(std::strstr(error_text([&] { bag::MessageSchema("a/Root", big); }).c_str(), "the limit is 1048576"));
    // 20,001 fields.
    std::string fields = "geometry_msgs/Vector3 angular_velocity\n";
    for (int i = 0; i < 20000; ++i)
        fields += "uint8 f" + std::to_string(i) + "\n";
    fields += vec;
    assert_non_null(std::strstr(error_text([&] { bag::MessageSchema("a/Root", fields); }).c_str(), "more than 20000 fields"));
    // A cycle three types long, found without recursion.
    assert_non_null(std::strstr(error_text([&] {
                                    bag::MessageSchema("a/Root", "a/A a\ngeometry_msgs/Vector3 angular_velocity\n" + vec +
                                                                     "===\nMSG: a/A\na/B b\n===\nMSG: a/B\na/C[] c\n"
                                                                     "===\nMSG: a/C\na/A a\n");
                                }).c_str(),
                                "contains itself"));
}

// Work per message: arrays of a million empty types cost nothing in ROS 1
// and the reading after them decodes exactly; in CDR an empty type is the
// one byte rosidl gives it. Types of two fields of the next, 40 deep,
// compile at once.
void test_decoding_work(void **)
{
    const std::string vec = "===\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
    const bag::MessageSchema empties("a/Root", "a/E1[1000] e\ngeometry_msgs/Vector3 angular_velocity\n" + vec +
                                                   "===\nMSG: a/E1\na/E2[1000] e\n===\nMSG: a/E2\nstd_msgs/Empty[1000] e\n"
                                                   "===\nMSG: std_msgs/Empty\n");
    const bag::ImuDecoder ros1(empties, bag::WireFormat::ros1, "");
    const double v[3] = {1.5, -2.25, 1e-3};
    bag::ImuValues out{};
    ros1.decode(reinterpret_cast<const std::uint8_t *>(v), sizeof v, out); // 1e9 empty elements, no bytes
    assert_true(out.gyro[0] == 1.5 && out.gyro[1] == -2.25 && out.gyro[2] == 1e-3);
    // CDR: std_msgs/Empty before the vector is one byte, then 7 of padding.
    const bag::MessageSchema one("a/Root", "std_msgs/Empty e\ngeometry_msgs/Vector3 angular_velocity\n" + vec +
                                               "===\nMSG: std_msgs/Empty\n");
    const bag::ImuDecoder cdr(one, bag::WireFormat::cdr, "");
    std::uint8_t payload[4 + 8 + 24] = {0x00, 0x01, 0x00, 0x00, 0x7f};
    std::memcpy(payload + 12, v, sizeof v);
    cdr.decode(payload, sizeof payload, out);
    assert_true(out.gyro[0] == 1.5 && out.gyro[2] == 1e-3);
    std::string diamond = "a/D0 d\ngeometry_msgs/Vector3 angular_velocity\n" + vec;
    for (int i = 0; i < 40; ++i)
        diamond += "===\nMSG: a/D" + std::to_string(i) + "\na/D" + std::to_string(i + 1) + " l\na/D" +
                   std::to_string(i + 1) + " r\n";
    diamond += "===\nMSG: a/D40\n";
    for (const auto format : {bag::WireFormat::ros1, bag::WireFormat::cdr}) {
        const bag::MessageSchema d("a/Root", diamond);
        const bag::ImuDecoder dec(d, format, ""); // would inline 2^40 steps
        // ROS 1: the diamond of empty types is no bytes; CDR: 2^40 bytes, so
        // a 36-byte payload is truncated, said at once.
        const std::string e = error_text([&] { dec.decode(payload, sizeof payload, out); });
        assert_true(format == bag::WireFormat::ros1 ? e.empty() || std::strstr(e.c_str(), "truncated") != nullptr
                                                    : std::strstr(e.c_str(), "truncated") != nullptr);
    }
}

// The inflation budget of a pass: 256 MiB + 128 times the file's size.
void test_inflate_budget(void **)
{
    bag::InflateBudget b(1000);
    const std::uint64_t limit = (std::uint64_t{256} << 20) + 128 * 1000;
    b.charge(limit - 1, "x");
    b.charge(1, "x");
    assert_non_null(std::strstr(error_text([&] { b.charge(1, "chunk at offset 7"); }).c_str(), "chunk at offset 7"));
    bag::InflateBudget huge(UINT64_MAX / 2); // no overflow in the limit
    huge.charge(UINT64_MAX / 4, "x");
}

} // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mcap_layouts),   cmocka_unit_test(test_mcap_topics),  cmocka_unit_test(test_custom_types),
        cmocka_unit_test(test_rosbag1),        cmocka_unit_test(test_rosbag2_sqlite), cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_definition_parser), cmocka_unit_test(test_definition_limits),
        cmocka_unit_test(test_decoding_work),     cmocka_unit_test(test_inflate_budget),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
