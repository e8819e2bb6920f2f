// The IIO backend against a fake sysfs tree written here and a FIFO standing
// in for /dev/iio:deviceN, fed by a writer thread with scans of three driver
// layouts: inv_mpu6050 (be:s16, legacy scan_elements/ + buffer/, timestamp
// after 2 bytes of padding), bmi160 (le:s16, buffer0/, no timestamp) and
// adis16475 (be:s32, buffer0/, timestamp). Decoded values are checked against
// the values written; the device's settings must be restored on close.
#include "source/device/iio_device.hpp"
#include "util/error.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <csetjmp>
extern "C" {
#include <cmocka.h>
}

using namespace gyrf::core;

static std::string g_root;

static void write_file(const std::string &path, const std::string &text)
{
    std::ofstream(path) << text << "\n";
}

static std::string read_file(const std::string &path)
{
    std::ifstream f(path);
    std::string s;
    std::getline(f, s);
    return s;
}

struct Layout {
    const char *name, *type;
    bool legacy, stamp;
    double scale;
    unsigned bytes; // storage bytes of a gyro element
    bool be;
};

// A device directory with gyro x, y, z (indices 0-2), an accel channel left
// disabled (index 3), and optionally a timestamp (index 4).
static std::string make_device(int n, const Layout &l)
{
    const std::string dev = g_root + "/sys/iio:device" + std::to_string(n);
    const std::string scan = dev + (l.legacy ? "/scan_elements" : "/buffer0");
    const std::string buf = dev + (l.legacy ? "/buffer" : "/buffer0");
    mkdir(dev.c_str(), 0755);
    mkdir(scan.c_str(), 0755);
    mkdir(buf.c_str(), 0755);
    write_file(dev + "/name", l.name);
    write_file(dev + "/sampling_frequency", "100");
    write_file(dev + "/sampling_frequency_available", "50 100 200");
    char s[64];
    std::snprintf(s, sizeof s, "%.12g", l.scale);
    write_file(dev + "/in_anglvel_scale", s);
    const char *axes[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
        write_file(dev + "/in_anglvel_" + axes[i] + "_raw", "0");
        write_file(scan + "/in_anglvel_" + axes[i] + "_en", "0");
        write_file(scan + "/in_anglvel_" + axes[i] + "_index", std::to_string(i));
        write_file(scan + "/in_anglvel_" + axes[i] + "_type", l.type);
    }
    write_file(scan + "/in_accel_x_en", "0");
    write_file(scan + "/in_accel_x_index", "3");
    write_file(scan + "/in_accel_x_type", l.type);
    if (l.stamp) {
        write_file(scan + "/in_timestamp_en", "0");
        write_file(scan + "/in_timestamp_index", "4");
        write_file(scan + "/in_timestamp_type", "le:s64/64>>0");
    }
    write_file(buf + "/enable", "0");
    write_file(buf + "/length", "2");
    const std::string fifo = g_root + "/dev/iio:device" + std::to_string(n);
    mkfifo(fifo.c_str(), 0600);
    return fifo;
}

static void put(std::vector<std::uint8_t> &v, std::size_t off, std::uint64_t x, std::size_t n, bool be)
{
    for (std::size_t i = 0; i < n; ++i)
        v[off + (be ? n - 1 - i : i)] = static_cast<std::uint8_t>(x >> (8 * i));
}

static std::int64_t raw_value(int k, int axis) { return (k * 37 + axis * 1000) % 30000 - 15000; }

// Scans for the layout; the timestamp skips 3 periods after scan 5 (a gap).
static std::vector<std::uint8_t> scans(const Layout &l, int count, std::size_t &scan_bytes)
{
    const std::size_t data = 3 * l.bytes;
    scan_bytes = l.stamp ? (data + 7) / 8 * 8 + 8 : (data + l.bytes - 1) / l.bytes * l.bytes;
    std::vector<std::uint8_t> out(scan_bytes * static_cast<std::size_t>(count), 0xA5);
    for (int k = 0; k < count; ++k) {
        const std::size_t base = scan_bytes * static_cast<std::size_t>(k);
        for (int a = 0; a < 3; ++a)
            put(out, base + a * l.bytes, static_cast<std::uint64_t>(raw_value(k, a)), l.bytes, l.be);
        if (l.stamp) {
            const std::int64_t t_ns = 1000000000ll + (k + (k > 5 ? 3 : 0)) * 10000000ll;
            put(out, base + (data + 7) / 8 * 8, static_cast<std::uint64_t>(t_ns), 8, false);
        }
    }
    return out;
}

static void run_layout(int n, const Layout &l)
{
    const std::string fifo = make_device(n, l);
    std::size_t scan_bytes = 0;
    const int count = 40;
    const std::vector<std::uint8_t> bytes = scans(l, count, scan_bytes);
    std::thread writer([&] {
        const int fd = open(fifo.c_str(), O_WRONLY);
        for (std::size_t off = 0; off < bytes.size(); off += scan_bytes * 7) // in bursts of 7 scans
            (void)!write(fd, bytes.data() + off, std::min(scan_bytes * 7, bytes.size() - off));
        close(fd);
    });
    const std::string buf = g_root + "/sys/iio:device" + std::to_string(n) + (l.legacy ? "/buffer" : "/buffer0");
    const std::string scan = g_root + "/sys/iio:device" + std::to_string(n) + (l.legacy ? "/scan_elements" : "/buffer0");
    {
        IioGyro g({g_root + "/sys", g_root + "/dev"}, l.name, 0.0, 128);
        assert_int_equal(g.axes(), 3);
        assert_true(read_file(buf + "/enable") == "1" && read_file(buf + "/length") == "128");
        assert_true(read_file(scan + "/in_anglvel_y_en") == "1");
        std::vector<double> t, v;
        for (int tries = 0; tries < 200 && t.size() < static_cast<std::size_t>(count); ++tries)
            g.read(t, v, 50);
        assert_int_equal(t.size(), count);
        for (int k = 0; k < count; ++k)
            for (int a = 0; a < 3; ++a)
                assert_true(std::abs(v[3 * k + a] - raw_value(k, a) * l.scale) <= 1e-15 * std::abs(raw_value(k, a) * l.scale) + 1e-300);
        if (l.stamp) {
            assert_true(std::abs(t[1] - t[0] - 0.01) < 1e-9);
            assert_int_equal(g.gaps(), 1);
            assert_int_equal(g.lost_samples(), 3);
        } else {
            assert_true(std::abs(t[1] - t[0] - 0.01) < 1e-12); // from the rate
        }
        std::printf("# %s: %d scans of %zu bytes decoded, %llu gap(s)\n", l.name, count, scan_bytes,
                    static_cast<unsigned long long>(g.gaps()));
    }
    writer.join();
    // Settings restored on close.
    assert_true(read_file(buf + "/enable") == "0" && read_file(buf + "/length") == "2");
    assert_true(read_file(scan + "/in_anglvel_y_en") == "0");
}

static void test_three_layouts(void **)
{
    run_layout(0, {"mpu6050", "be:s16/16>>0", true, true, 0.001064724, 2, true});
    run_layout(1, {"bmi160", "le:s16/16>>0", false, false, 0.000266316, 2, false});
    run_layout(2, {"adis16475", "be:s32/32>>0", false, true, 6.658e-08, 4, true});
}

// accel=1: in_accel_x/y/z after the gyro, scaled by in_accel_scale (the
// kernel's m/s^2 per LSB; here an MPU6050 at +-2 g: 9.80665 / 16384).
static void test_accelerometer_channels(void **)
{
    const Layout l{"mpu6050acc", "le:s16/16>>0", false, false, 0.001, 2, false};
    const std::string fifo = make_device(11, l);
    const std::string dev = g_root + "/sys/iio:device11", scan = dev + "/buffer0";
    const double accel_scale = 9.80665 / 16384.0;
    char sc[64];
    std::snprintf(sc, sizeof sc, "%.17g", accel_scale);
    write_file(dev + "/in_accel_scale", sc);
    for (int i = 0; i < 3; ++i) {
        const std::string a = std::string(1, "xyz"[i]);
        write_file(scan + "/in_accel_" + a + "_en", "0");
        write_file(scan + "/in_accel_" + a + "_index", std::to_string(3 + i));
        write_file(scan + "/in_accel_" + a + "_type", l.type);
    }
    const int count = 12;
    std::vector<std::uint8_t> bytes(12 * static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k)
        for (int c = 0; c < 6; ++c)
            put(bytes, 12 * static_cast<std::size_t>(k) + 2 * static_cast<std::size_t>(c),
                static_cast<std::uint64_t>(raw_value(k, c)), 2, false);
    std::thread writer([&] {
        const int fd = open(fifo.c_str(), O_WRONLY);
        (void)!write(fd, bytes.data(), bytes.size());
        close(fd);
    });
    {
        IioGyro g({g_root + "/sys", g_root + "/dev"}, l.name, 0.0, 16, true);
        assert_int_equal(g.axes(), 6);
        assert_int_equal(g.accel_axis_names().size(), 3);
        assert_true(read_file(scan + "/in_accel_z_en") == "1");
        std::vector<double> t, v;
        for (int tries = 0; tries < 200 && t.size() < static_cast<std::size_t>(count); ++tries)
            g.read(t, v, 50);
        assert_int_equal(t.size(), count);
        for (int k = 0; k < count; ++k)
            for (int c = 0; c < 6; ++c) {
                const double want = raw_value(k, c) * (c < 3 ? l.scale : accel_scale);
                assert_true(std::abs(v[6 * static_cast<std::size_t>(k) + static_cast<std::size_t>(c)] - want) <=
                            1e-15 * std::abs(want));
            }
    }
    writer.join();
    assert_true(read_file(scan + "/in_accel_z_en") == "0"); // restored
    // A device without accelerometer channels refuses accel=1.
    make_device(12, {"gyroonly", "le:s16/16>>0", false, false, 0.001, 2, false});
    std::remove((g_root + "/sys/iio:device12/buffer0/in_accel_x_en").c_str());
    bool threw = false;
    try {
        IioGyro g({g_root + "/sys", g_root + "/dev"}, "gyroonly", 0.0, 16, true);
    } catch (const Error &e) {
        threw = std::strstr(e.what(), "no accelerometer channels") != nullptr;
    }
    assert_true(threw);
}

static void test_short_read(void **)
{
    const Layout l{"shorty", "le:s16/16>>0", false, true, 1.0, 2, false};
    const std::string fifo = make_device(3, l);
    std::thread writer([&] {
        const int fd = open(fifo.c_str(), O_WRONLY);
        const unsigned char half[10] = {0};
        (void)!write(fd, half, sizeof half); // 10 bytes of a 16-byte scan
        close(fd);
    });
    bool threw = false;
    {
        IioGyro g({g_root + "/sys", g_root + "/dev"}, "3");
        std::vector<double> t, v;
        try {
            for (int i = 0; i < 100; ++i)
                g.read(t, v, 50);
        } catch (const Error &e) {
            threw = e.kind() == ErrorKind::io && std::string(e.what()).find("short read") != std::string::npos;
        }
    }
    writer.join();
    assert_true(threw);
}

// Another reader holds the buffer: the kernel's open() fails with EBUSY.
static int open_busy(const char *)
{
    errno = EBUSY;
    return -1;
}

static void test_busy_device(void **)
{
    make_device(7, {"busy", "le:s16/16>>0", false, false, 1.0, 2, false});
    IioRoots roots{g_root + "/sys", g_root + "/dev"};
    roots.open_node = open_busy;
    bool busy = false;
    try {
        IioGyro g(roots, "busy");
    } catch (const Error &e) {
        std::printf("# %s\n", e.what());
        busy = e.kind() == ErrorKind::io && std::string(e.what()).find("device busy") != std::string::npos;
    }
    assert_true(busy);
    // Nothing left enabled behind.
    assert_true(read_file(g_root + "/sys/iio:device7/buffer0/enable") == "0");
    assert_true(read_file(g_root + "/sys/iio:device7/buffer0/in_anglvel_z_en") == "0");
}

static void test_bad_devices(void **)
{
    auto kind_of = [](const std::string &which) {
        try {
            IioGyro g({g_root + "/sys", g_root + "/dev"}, which);
        } catch (const Error &e) {
            std::printf("# %s: %s\n", which.c_str(), e.what());
            return static_cast<int>(e.kind());
        }
        return -1;
    };
    assert_int_equal(kind_of("nosuchgyro"), static_cast<int>(ErrorKind::io));
    assert_int_equal(kind_of("9"), static_cast<int>(ErrorKind::io));
    // An accelerometer only: no gyro channel.
    const std::string dev = g_root + "/sys/iio:device5";
    mkdir(dev.c_str(), 0755);
    write_file(dev + "/name", "adxl345");
    write_file(dev + "/in_accel_x_raw", "0");
    assert_int_equal(kind_of("adxl345"), static_cast<int>(ErrorKind::bad_data));
    // A gyro with a buffer but no device node: no such device, and the sysfs
    // settings it touched are put back.
    make_device(6, {"ghost", "le:s16/16>>0", false, false, 1.0, 2, false});
    unlink((g_root + "/dev/iio:device6").c_str());
    assert_int_equal(kind_of("ghost"), static_cast<int>(ErrorKind::io));
    assert_true(read_file(g_root + "/sys/iio:device6/buffer0/enable") == "0");
    assert_true(read_file(g_root + "/sys/iio:device6/buffer0/in_anglvel_x_en") == "0");
    // Listing finds the gyros, not the accelerometer.
    const auto gyros = iio_list_gyros({g_root + "/sys", g_root + "/dev"});
    bool accel_listed = false;
    for (const auto &g : gyros)
        accel_listed |= g.name == "adxl345";
    assert_false(accel_listed);
    assert_true(gyros.size() >= 4 && gyros[0].name == "mpu6050" && gyros[0].axes.size() == 3 &&
                gyros[0].sampling_frequency_hz == 100.0);
}

// Hostile attributes: each refused at open with the attribute named, and the
// settings touched put back.
static void test_hostile_attributes(void **)
{
    struct Case {
        const char *what, *file, *text, *expect;
    };
    const Case cases[] = {
        {"garbage scale", "in_anglvel_scale", "banana", "in_anglvel_scale: \"banana\" is not a finite number"},
        {"empty scale", "in_anglvel_scale", "", "is not a finite number"},
        {"nan scale", "in_anglvel_scale", "nan", "is not a finite number"},
        {"scale -1e308", "in_anglvel_scale", "-1e308", "would not convert to finite"},
        {"zero scale", "in_anglvel_scale", "0", "would not convert to finite nonzero"},
        {"scale with a tail", "in_anglvel_x_scale", "0.001 rad", "is not a finite number"},
        {"garbage offset", "in_anglvel_offset", "x", "in_anglvel_offset"},
        {"malformed index", "buffer0/in_anglvel_y_index", "1x", "in_anglvel_y_index: \"1x\" is not a scan index"},
        {"negative index", "buffer0/in_anglvel_y_index", "-1", "is not a scan index"},
        {"index 2^32-1", "buffer0/in_anglvel_y_index", "4294967295", "is not a scan index"},
    };
    int n = 20;
    for (const Case &c : cases) {
        make_device(n, {"hostile", "le:s16/16>>0", false, false, 0.001, 2, false});
        const std::string dev = g_root + "/sys/iio:device" + std::to_string(n);
        write_file(dev + "/" + c.file, c.text);
        std::string message;
        try {
            IioGyro g({g_root + "/sys", g_root + "/dev"}, std::to_string(n));
        } catch (const Error &e) {
            message = e.what();
        }
        std::printf("# %s: %s\n", c.what, message.c_str());
        assert_true(message.find(c.expect) != std::string::npos);
        assert_true(read_file(dev + "/buffer0/enable") == "0");
        assert_true(read_file(dev + "/buffer0/in_anglvel_x_en") == "0");
        ++n;
    }
    // buffer=0, and a device node that is a regular file (it would read as
    // endless end-of-file: a busy loop).
    make_device(n, {"hostile", "le:s16/16>>0", false, false, 0.001, 2, false});
    bool refused = false;
    try {
        IioGyro g({g_root + "/sys", g_root + "/dev"}, std::to_string(n), 0.0, 0);
    } catch (const Error &e) {
        refused = std::string(e.what()).find("buffer=0") != std::string::npos;
    }
    assert_true(refused);
    const std::string node = g_root + "/dev/iio:device" + std::to_string(n);
    unlink(node.c_str());
    write_file(node, "not a device");
    std::string message;
    try {
        IioGyro g({g_root + "/sys", g_root + "/dev"}, std::to_string(n));
    } catch (const Error &e) {
        message = e.what();
    }
    std::printf("# regular file as node: %s\n", message.c_str());
    assert_true(message.find("not a character device") != std::string::npos);
    // Listing a folder that does not exist is an error, not an empty list.
    bool listed = true;
    try {
        iio_list_gyros({g_root + "/no-such-sysfs", g_root + "/dev"});
    } catch (const Error &e) {
        listed = e.kind() != ErrorKind::io;
    }
    assert_false(listed);
}

// A u64 element decodes unsigned: 2^64 - 1 is 1.8e19, not -1.
static void test_unsigned_64(void **)
{
    std::vector<IioElement> e{{0, parse_iio_type("le:u64/64>>0"), 0}, {1, parse_iio_type("le:s64/64>>0"), 0}};
    iio_layout(e);
    std::vector<std::uint8_t> scan(16, 0xff);
    assert_true(iio_value(scan.data(), e[0]) == 18446744073709551615.0);
    assert_true(iio_value(scan.data(), e[1]) == -1.0);
}

int main(void)
{
    char tmpl[] = "/tmp/gyrf-iio-XXXXXX";
    g_root = mkdtemp(tmpl);
    mkdir((g_root + "/sys").c_str(), 0755);
    mkdir((g_root + "/dev").c_str(), 0755);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_layouts),
        cmocka_unit_test(test_short_read),
        cmocka_unit_test(test_accelerometer_channels),
        cmocka_unit_test(test_busy_device),
        cmocka_unit_test(test_bad_devices),
        cmocka_unit_test(test_hostile_attributes),
        cmocka_unit_test(test_unsigned_64),
    };
    const int rc = cmocka_run_group_tests(tests, NULL, NULL);
    (void)!std::system(("rm -rf " + g_root).c_str());
    return rc;
}
