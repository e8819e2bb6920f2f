// Bag reading speed through the public API ("bag:" source, gyrf_source_read_ns),
// against the baseline of parsing the same samples from an in-memory CSV text
// (stamp and six values per line, std::from_chars), measured in the same run.
//
// The bags are written here, at setup, in /tmp: an MCAP file with
// uncompressed chunks, one with zstd chunks, and a ROS 1 bag with uncompressed
// chunks, each holding kMessages sensor_msgs/Imu messages of the size ROS
// writes (324 bytes of CDR, 320 of ROS 1 serialization). This writer serves
// the benchmark only; the readers' correctness is tested on bags written by
// the formats' own writers (tests/fixtures/bags).
//
//   bash bench/run_bags.sh [BUILD_DIR]   prints messages/s and the ratios
#include <gyrf/gyrf.h>

#include <benchmark/benchmark.h>
#include <zlib.h>
#include <zstd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <random>
#include <vector>

namespace {

constexpr std::size_t kMessages = 1000000;
constexpr std::size_t kPerChunk = 3000; // about 1 MiB of messages per chunk

struct Bytes {
    std::vector<std::uint8_t> b;
    template <class T> void put(T v)
    {
        put_bytes(&v, sizeof v);
    }
    void put_bytes(const void *p, std::size_t n)
    {
        if (n == 0)
            return;
        // resize + memcpy, not insert: GCC 12 at -O3 warns falsely (-Wnonnull) on vector::insert.
        const std::size_t at = b.size();
        b.resize(at + n);
        std::memcpy(b.data() + at, p, n);
    }
    void put_str32(const std::string &s)
    {
        put(static_cast<std::uint32_t>(s.size()));
        put_bytes(s.data(), s.size());
    }
};

double sample(std::size_t i, int axis) { return 1e-3 * std::sin(0.37 * static_cast<double>(i) + axis) + axis; }
std::int64_t stamp(std::size_t i) { return 1700000000000000000 + static_cast<std::int64_t>(i) * 5000000 + 123; }

const char *kImuRos2 = "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
                       "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
                       "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n"
                       "===\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
                       "===\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
                       "===\nMSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
                       "===\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";

// One sensor_msgs/Imu in CDR (little-endian, 8-byte alignment from the payload start).
void cdr_imu(Bytes &out, std::size_t i)
{
    const std::size_t base = out.b.size();
    out.put_bytes("\x00\x01\x00\x00", 4);
    const std::int64_t t = stamp(i);
    out.put(static_cast<std::int32_t>(t / 1000000000));
    out.put(static_cast<std::uint32_t>(t % 1000000000));
    out.put(std::uint32_t{9});
    out.put_bytes("imu_link", 9);
    while ((out.b.size() - base - 4) % 8)
        out.b.push_back(0);
    double block[37] = {0, 0, 0, 1};
    for (int a = 0; a < 3; ++a) {
        block[13 + a] = sample(i, a);
        block[25 + a] = sample(i, 3 + a);
    }
    out.put_bytes(block, sizeof block);
}

// One in ROS 1 serialization: seq, stamp, frame_id, then the 37 doubles.
void ros1_imu(Bytes &out, std::size_t i)
{
    const std::int64_t t = stamp(i);
    out.put(static_cast<std::uint32_t>(i));
    out.put(static_cast<std::uint32_t>(t / 1000000000));
    out.put(static_cast<std::uint32_t>(t % 1000000000));
    out.put_str32("imu_link");
    double block[37] = {0, 0, 0, 1};
    for (int a = 0; a < 3; ++a) {
        block[13 + a] = sample(i, a);
        block[25 + a] = sample(i, 3 + a);
    }
    out.put_bytes(block, sizeof block);
}

void write_file(const std::string &path, const Bytes &b)
{
    FILE *f = std::fopen(path.c_str(), "wb");
    std::fwrite(b.b.data(), 1, b.b.size(), f);
    std::fclose(f);
}

void mcap_record(Bytes &out, std::uint8_t op, const Bytes &content)
{
    out.put(op);
    out.put(static_cast<std::uint64_t>(content.b.size()));
    out.put_bytes(content.b.data(), content.b.size());
}

std::string write_mcap(bool zstd)
{
    const std::string path = std::string("/tmp/gyrf-bench-") + (zstd ? "zstd" : "plain") + ".mcap";
    Bytes f;
    f.put_bytes("\x89MCAP0\r\n", 8);
    Bytes h;
    h.put_str32("ros2");
    h.put_str32("gyrf bench");
    mcap_record(f, 0x01, h);
    Bytes s;
    s.put(std::uint16_t{1});
    s.put_str32("sensor_msgs/msg/Imu");
    s.put_str32("ros2msg");
    s.put_str32(kImuRos2);
    mcap_record(f, 0x03, s);
    Bytes c;
    c.put(std::uint16_t{1});
    c.put(std::uint16_t{1});
    c.put_str32("/imu/data");
    c.put_str32("cdr");
    c.put(std::uint32_t{0});
    mcap_record(f, 0x04, c);
    for (std::size_t first = 0; first < kMessages; first += kPerChunk) {
        Bytes records;
        for (std::size_t i = first; i < first + kPerChunk && i < kMessages; ++i) {
            Bytes m;
            m.put(std::uint16_t{1});
            m.put(static_cast<std::uint32_t>(i));
            m.put(static_cast<std::uint64_t>(stamp(i)));
            m.put(static_cast<std::uint64_t>(stamp(i)));
            cdr_imu(m, i);
            mcap_record(records, 0x05, m);
        }
        const auto crc = static_cast<std::uint32_t>(crc32(0, records.b.data(), static_cast<uInt>(records.b.size())));
        std::vector<std::uint8_t> packed = records.b;
        if (zstd) {
            packed.resize(ZSTD_compressBound(records.b.size()));
            packed.resize(ZSTD_compress(packed.data(), packed.size(), records.b.data(), records.b.size(), 3));
        }
        Bytes chunk;
        chunk.put(static_cast<std::uint64_t>(stamp(first)));
        chunk.put(static_cast<std::uint64_t>(stamp(first + kPerChunk - 1)));
        chunk.put(static_cast<std::uint64_t>(records.b.size()));
        chunk.put(crc);
        chunk.put_str32(zstd ? "zstd" : "");
        chunk.put(static_cast<std::uint64_t>(packed.size()));
        chunk.put_bytes(packed.data(), packed.size());
        mcap_record(f, 0x06, chunk);
    }
    Bytes end;
    end.put(std::uint32_t{0});
    mcap_record(f, 0x0F, end);
    Bytes footer;
    footer.put(std::uint64_t{0});
    footer.put(std::uint64_t{0});
    footer.put(std::uint32_t{0});
    mcap_record(f, 0x02, footer);
    f.put_bytes("\x89MCAP0\r\n", 8);
    write_file(path, f);
    return path;
}

void ros1_record(Bytes &out, const std::vector<std::pair<std::string, Bytes>> &fields, const Bytes &data)
{
    Bytes h;
    for (const auto &[name, value] : fields) {
        h.put(static_cast<std::uint32_t>(name.size() + 1 + value.b.size()));
        h.put_bytes(name.data(), name.size());
        h.b.push_back('=');
        h.put_bytes(value.b.data(), value.b.size());
    }
    out.put(static_cast<std::uint32_t>(h.b.size()));
    out.put_bytes(h.b.data(), h.b.size());
    out.put(static_cast<std::uint32_t>(data.b.size()));
    out.put_bytes(data.b.data(), data.b.size());
}

template <class T> Bytes value(T v)
{
    Bytes b;
    b.put(v);
    return b;
}
Bytes text(const std::string &s)
{
    Bytes b;
    b.put_bytes(s.data(), s.size());
    return b;
}

std::string write_rosbag1()
{
    const std::string path = "/tmp/gyrf-bench-plain.bag";
    const std::string def = "Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
                            "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
                            "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n"
                            "===\nMSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n"
                            "===\nMSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
                            "===\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
    Bytes f;
    f.put_bytes("#ROSBAG V2.0\n", 13);
    Bytes pad;
    pad.b.assign(4096 - 13 - 4 - 4 - 4 - 69, ' ');
    ros1_record(f, {{"op", value(std::uint8_t{3})}, {"index_pos", value(std::uint64_t{0})},
                    {"conn_count", value(std::uint32_t{1})}, {"chunk_count", value(std::uint32_t{0})}},
                pad);
    for (std::size_t first = 0; first < kMessages; first += kPerChunk) {
        Bytes records;
        if (first == 0) {
            Bytes conn;
            for (const auto &[k, v] : std::vector<std::pair<std::string, std::string>>{
                     {"topic", "/imu/data"}, {"type", "sensor_msgs/Imu"}, {"md5sum", "6a62c6daae103f4ff57a132d6f95cec2"},
                     {"message_definition", def}}) {
                conn.put(static_cast<std::uint32_t>(k.size() + 1 + v.size()));
                conn.put_bytes(k.data(), k.size());
                conn.b.push_back('=');
                conn.put_bytes(v.data(), v.size());
            }
            ros1_record(records, {{"op", value(std::uint8_t{7})}, {"conn", value(std::uint32_t{0})}, {"topic", text("/imu/data")}},
                        conn);
        }
        for (std::size_t i = first; i < first + kPerChunk && i < kMessages; ++i) {
            Bytes m;
            ros1_imu(m, i);
            const std::int64_t t = stamp(i);
            Bytes time;
            time.put(static_cast<std::uint32_t>(t / 1000000000));
            time.put(static_cast<std::uint32_t>(t % 1000000000));
            ros1_record(records, {{"op", value(std::uint8_t{2})}, {"conn", value(std::uint32_t{0})}, {"time", time}}, m);
        }
        ros1_record(f, {{"op", value(std::uint8_t{5})}, {"compression", text("none")},
                        {"size", value(static_cast<std::uint32_t>(records.b.size()))}},
                    records);
    }
    write_file(path, f);
    return path;
}

// The samples as CSV text in memory: the baseline's input.
const std::string &csv_text()
{
    static const std::string text = [] {
        std::string t;
        t.reserve(kMessages * 140);
        char line[256];
        for (std::size_t i = 0; i < kMessages; ++i) {
            int n = std::snprintf(line, sizeof line, "%lld", static_cast<long long>(stamp(i)));
            for (int a = 0; a < 6; ++a)
                n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.17g", sample(i, a));
            line[n++] = '\n';
            t.append(line, static_cast<std::size_t>(n));
        }
        return t;
    }();
    return text;
}

void BM_csv_in_memory(benchmark::State &state)
{
    const std::string &text = csv_text();
    std::vector<std::int64_t> t(kMessages);
    std::vector<double> v(kMessages * 6);
    for (auto _ : state) {
        const char *p = text.data(), *end = p + text.size();
        std::size_t row = 0;
        while (p < end) {
            long long s = 0;
            p = std::from_chars(p, end, s).ptr;
            t[row] = s;
            for (int a = 0; a < 6; ++a)
                p = std::from_chars(p + 1, end, v[row * 6 + static_cast<std::size_t>(a)]).ptr;
            ++p; // '\n'
            ++row;
        }
        benchmark::DoNotOptimize(v.data());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kMessages));
}

// PX4 ULogs (the layout of PX4's "ULog File Format"): sensor_combined, one
// sample a message (what every log holds), or the raw FIFO topics of the
// high-rate profile, 8 samples a message for gyro and accelerometer each,
// read as the paired sensor_imu_fifo. kMessages samples either way.
std::string write_ulog(bool fifo)
{
    const std::string path = fifo ? "/tmp/gyrf-bench-fifo.ulg" : "/tmp/gyrf-bench-combined.ulg";
    std::string out("ULog\x01\x12\x35\x01", 8);
    out.append(8, '\0');
    auto msg = [&](char type, const std::string &payload) {
        const auto n = static_cast<std::uint16_t>(payload.size());
        out.append(reinterpret_cast<const char *>(&n), 2);
        out.push_back(type);
        out += payload;
    };
    auto u16 = [](std::uint16_t v) { return std::string(reinterpret_cast<const char *>(&v), 2); };
    msg('B', std::string(40, '\0'));
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    if (!fifo) {
        msg('F', "sensor_combined:uint64_t timestamp;float[3] gyro_rad;uint32_t gyro_integral_dt;"
                 "int32_t accelerometer_timestamp_relative;float[3] accelerometer_m_s2;uint32_t accelerometer_integral_dt;");
        msg('A', std::string(1, '\0') + u16(0) + "sensor_combined");
        for (std::size_t i = 0; i < kMessages; ++i) {
            std::string d = u16(0);
            const std::uint64_t t = 1000000 + 5000 * i;
            d.append(reinterpret_cast<const char *>(&t), 8);
            float g[3] = {float(0.01 * noise(rng)), float(0.01 * noise(rng)), float(0.01 * noise(rng))};
            d.append(reinterpret_cast<const char *>(g), 12);
            const std::uint32_t dt = 5000;
            const std::int32_t rel = 0;
            d.append(reinterpret_cast<const char *>(&dt), 4);
            d.append(reinterpret_cast<const char *>(&rel), 4);
            float a[3] = {float(0.1 * noise(rng)), float(0.1 * noise(rng)), float(9.8 + 0.1 * noise(rng))};
            d.append(reinterpret_cast<const char *>(a), 12);
            d.append(reinterpret_cast<const char *>(&dt), 4);
            msg('D', d);
        }
    } else {
        const std::string format = "uint64_t timestamp;uint64_t timestamp_sample;uint32_t device_id;float dt;"
                                   "float scale;uint8_t samples;int16_t[32] x;int16_t[32] y;int16_t[32] z;";
        msg('F', "sensor_gyro_fifo:" + format);
        msg('F', "sensor_accel_fifo:" + format);
        msg('A', std::string(1, '\0') + u16(0) + "sensor_gyro_fifo");
        msg('A', std::string(1, '\0') + u16(1) + "sensor_accel_fifo");
        for (std::size_t b = 0; b < kMessages; b += 8)
            for (std::uint16_t id = 0; id < 2; ++id) {
                std::string d = u16(id);
                const std::uint64_t t = 1000000 + 1000 * (b + 7);
                d.append(reinterpret_cast<const char *>(&t), 8);
                d.append(reinterpret_cast<const char *>(&t), 8);
                const std::uint32_t dev = 1;
                const float dt = 1000.0f, scale = 1e-3f;
                d.append(reinterpret_cast<const char *>(&dev), 4);
                d.append(reinterpret_cast<const char *>(&dt), 4);
                d.append(reinterpret_cast<const char *>(&scale), 4);
                d.push_back(8);
                for (int axis = 0; axis < 3; ++axis)
                    for (int i = 0; i < 32; ++i) {
                        const auto v = static_cast<std::int16_t>(i < 8 ? std::lround(30.0 * noise(rng)) : 0);
                        d.append(reinterpret_cast<const char *>(&v), 2);
                    }
                msg('D', d);
            }
    }
    std::FILE *f = std::fopen(path.c_str(), "wb");
    std::fwrite(out.data(), 1, out.size(), f);
    std::fclose(f);
    return path;
}

// ArduPilot DataFlash logs (LogStructure.h's layouts): IMU, one six-axis
// sample a message for one instance (what every log holds), or the raw GYR
// and ACC messages, one sensor's sample each, read as the paired GYR+ACC.
// kMessages samples either way.
std::string write_dataflash(bool raw)
{
    const std::string path = raw ? "/tmp/gyrf-bench-gyracc.bin" : "/tmp/gyrf-bench-imu.bin";
    std::string out;
    auto put = [&](const void *p, std::size_t n) { out.append(static_cast<const char *>(p), n); };
    auto fmt = [&](std::uint8_t type, std::uint8_t length, const char *name, const char *format, const char *columns) {
        char rec[89] = {'\xa3', '\x95', '\x80'};
        rec[3] = static_cast<char>(type);
        rec[4] = static_cast<char>(length);
        std::strncpy(rec + 5, name, 4);
        std::strncpy(rec + 9, format, 16);
        std::strncpy(rec + 25, columns, 64);
        put(rec, sizeof rec);
    };
    fmt(128, 89, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns");
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    const char head[2] = {'\xa3', '\x95'};
    if (!raw) {
        fmt(163, 54, "IMU", "QBffffffIIfBBHH", "TimeUS,I,GyrX,GyrY,GyrZ,AccX,AccY,AccZ,EG,EA,T,GH,AH,GHz,AHz");
        for (std::size_t i = 0; i < kMessages; ++i) {
            put(head, 2);
            out.push_back(static_cast<char>(163));
            const std::uint64_t t = 1000000 + 2500 * i;
            put(&t, 8);
            out.push_back(0);
            float v[6] = {float(0.01 * noise(rng)), float(0.01 * noise(rng)), float(0.01 * noise(rng)),
                          float(0.1 * noise(rng)),  float(0.1 * noise(rng)),  float(9.8 + 0.1 * noise(rng))};
            put(v, sizeof v);
            const char tail[8 + 4 + 2 + 4] = {};
            put(tail, sizeof tail);
        }
    } else {
        fmt(173, 32, "GYR", "QBQfff", "TimeUS,I,SampleUS,GyrX,GyrY,GyrZ");
        fmt(172, 32, "ACC", "QBQfff", "TimeUS,I,SampleUS,AccX,AccY,AccZ");
        for (std::size_t i = 0; i < kMessages; ++i)
            for (std::uint8_t type : {std::uint8_t{173}, std::uint8_t{172}}) {
                put(head, 2);
                out.push_back(static_cast<char>(type));
                const std::uint64_t sample = 1000000 + 1000 * i, t = sample + 150;
                put(&t, 8);
                out.push_back(0);
                put(&sample, 8);
                float v[3] = {float(0.01 * noise(rng)), float(0.01 * noise(rng)), float(0.01 * noise(rng))};
                put(v, sizeof v);
            }
    }
    std::FILE *f = std::fopen(path.c_str(), "wb");
    std::fwrite(out.data(), 1, out.size(), f);
    std::fclose(f);
    return path;
}

void read_bag(benchmark::State &state, const std::string &path, const std::string &query = "")
{
    std::vector<std::int64_t> t(1 << 14);
    std::vector<double> v((1 << 14) * 6);
    const std::string uri = "bag:" + path + query;
    for (auto _ : state) {
        gyrf_source *s = nullptr;
        if (gyrf_source_open(&s, uri.c_str()) != GYRF_OK) {
            state.SkipWithError(gyrf_source_open_error());
            return;
        }
        std::size_t total = 0, n = 0;
        while (gyrf_source_read_ns(s, t.data(), v.data(), t.size(), &n, 0) == GYRF_OK && n > 0)
            total += n;
        gyrf_source_close(s);
        if (total != kMessages) {
            state.SkipWithError("wrong message count");
            return;
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kMessages));
}

void BM_mcap_uncompressed(benchmark::State &state)
{
    static const std::string path = write_mcap(false);
    read_bag(state, path);
}
void BM_mcap_zstd(benchmark::State &state)
{
    static const std::string path = write_mcap(true);
    read_bag(state, path);
}
void BM_rosbag1_uncompressed(benchmark::State &state)
{
    static const std::string path = write_rosbag1();
    read_bag(state, path);
}

void BM_ulog_sensor_combined(benchmark::State &state)
{
    static const std::string path = write_ulog(false);
    read_bag(state, path, "?topic=sensor_combined");
}
void BM_ulog_fifo(benchmark::State &state)
{
    static const std::string path = write_ulog(true);
    read_bag(state, path, "?topic=sensor_imu_fifo");
}

void BM_dataflash_imu(benchmark::State &state)
{
    static const std::string path = write_dataflash(false);
    read_bag(state, path, "?topic=IMU");
}
void BM_dataflash_gyr_acc(benchmark::State &state)
{
    static const std::string path = write_dataflash(true);
    read_bag(state, path, "?topic=GYR+ACC");
}

BENCHMARK(BM_csv_in_memory)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_dataflash_imu)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_dataflash_gyr_acc)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ulog_sensor_combined)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ulog_fifo)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_mcap_uncompressed)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_mcap_zstd)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_rosbag1_uncompressed)->Unit(benchmark::kMillisecond)->MinTime(1.0);

} // namespace

BENCHMARK_MAIN();
