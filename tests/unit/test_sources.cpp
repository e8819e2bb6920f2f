// IIO scan decoding and the serial protocol decoders, against byte streams
// built here from known values (an encoder written for the test).
#include "source/decode/iio_scan.hpp"
#include "source/decode/protocols.hpp"
#include "source/decode/source_uri.hpp"
#include "util/error.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <csetjmp>
extern "C" {
#include <cmocka.h>
}

using namespace gyrf::core;

static bool throws_bad_data(const std::string &type)
{
    try {
        parse_iio_type(type);
    } catch (const Error &e) {
        return e.kind() == ErrorKind::bad_data;
    }
    return false;
}

static void test_iio_type_strings(void **)
{
    const IioType mpu = parse_iio_type("be:s16/16>>0\n"); // inv_mpu6050
    assert_true(mpu.big_endian && mpu.is_signed && mpu.bits == 16 && mpu.storage_bits == 16 && mpu.shift == 0);
    const IioType bmi = parse_iio_type("le:s16/16>>0"); // bmi160
    assert_false(bmi.big_endian);
    const IioType adis = parse_iio_type("be:s32/32>>0"); // adis16475
    assert_true(adis.storage_bits == 32 && adis.bytes() == 4);
    const IioType ts = parse_iio_type("le:s64/64>>0"); // timestamp
    assert_true(ts.bits == 64 && ts.bytes() == 8);
    const IioType rep = parse_iio_type("le:u12/16X2>>4");
    assert_true(!rep.is_signed && rep.bits == 12 && rep.repeat == 2 && rep.shift == 4 && rep.bytes() == 4);
    for (const char *bad : {"", "xe:s16/16>>0", "be:x16/16>>0", "be:s16/16", "be:s16>>0", "be:s17/16>>0",
                            "be:s16/24>>0", "be:s12/16>>8", "be:s16/16X0>>0", "be:s16/16>>0junk", "be:s0/16>>0",
                            "be:s99999999999/16>>0"})
        assert_true(throws_bad_data(bad));
}

// Little helper: write v into storage of n bytes with the given endianness.
static void put(std::vector<std::uint8_t> &scan, std::size_t off, std::uint64_t v, std::size_t n, bool be)
{
    for (std::size_t i = 0; i < n; ++i)
        scan[off + (be ? n - 1 - i : i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

static void test_iio_layouts(void **)
{
    // inv_mpu6050 gyro x, y, z (indices 4..6, be:s16) + timestamp (index 7): the
    // timestamp aligns to 8, the scan is 16 bytes (6 data, 2 padding, 8 stamp).
    std::vector<IioElement> e = {{7, parse_iio_type("le:s64/64>>0"), 0},
                                 {4, parse_iio_type("be:s16/16>>0"), 0},
                                 {6, parse_iio_type("be:s16/16>>0"), 0},
                                 {5, parse_iio_type("be:s16/16>>0"), 0}};
    assert_int_equal(iio_layout(e), 16);
    assert_int_equal(e[0].index, 4);
    assert_int_equal(e[0].offset, 0);
    assert_int_equal(e[1].offset, 2);
    assert_int_equal(e[2].offset, 4);
    assert_int_equal(e[3].offset, 8);
    std::vector<std::uint8_t> scan(16, 0xEE);
    put(scan, 0, static_cast<std::uint16_t>(-1234), 2, true);
    put(scan, 2, 32767, 2, true);
    put(scan, 4, static_cast<std::uint16_t>(-32768), 2, true);
    put(scan, 8, 1700000000123456789ull, 8, false);
    assert_true(iio_decode(scan.data(), e[0]) == -1234);
    assert_true(iio_decode(scan.data(), e[1]) == 32767);
    assert_true(iio_decode(scan.data(), e[2]) == -32768);
    assert_true(iio_decode(scan.data(), e[3]) == 1700000000123456789ll);
    // adis16475: be:s32 gyro x, y, z + timestamp: 12 bytes, stamp at 16, scan 24.
    std::vector<IioElement> a = {{0, parse_iio_type("be:s32/32>>0"), 0}, {1, parse_iio_type("be:s32/32>>0"), 0},
                                 {2, parse_iio_type("be:s32/32>>0"), 0}, {3, parse_iio_type("le:s64/64>>0"), 0}};
    assert_int_equal(iio_layout(a), 24);
    assert_int_equal(a[3].offset, 16);
    // A 12-bit value shifted by 4 in 16 bits, sign-extended.
    std::vector<IioElement> s = {{0, parse_iio_type("le:s12/16>>4"), 0}};
    assert_int_equal(iio_layout(s), 2);
    std::vector<std::uint8_t> b(2);
    put(b, 0, (static_cast<std::uint16_t>(-100) & 0x0FFFu) << 4 | 0xF, 2, false);
    assert_true(iio_decode(b.data(), s[0]) == -100);
    // Duplicate indices are refused.
    std::vector<IioElement> d = {{1, parse_iio_type("le:s16/16>>0"), 0}, {1, parse_iio_type("le:s16/16>>0"), 0}};
    bool threw = false;
    try {
        iio_layout(d);
    } catch (const Error &) {
        threw = true;
    }
    assert_true(threw);
}

// --- serial protocols: the test's own encoders ---
static std::string vn_sentence(const std::string &body)
{
    unsigned char sum = 0;
    for (char c : body)
        sum = static_cast<unsigned char>(sum ^ static_cast<unsigned char>(c));
    char tail[8];
    std::snprintf(tail, sizeof tail, "*%02X\r\n", sum);
    return "$" + body + tail;
}

static std::vector<std::uint8_t> wit_frame(std::uint8_t type, const std::int16_t v[4])
{
    std::vector<std::uint8_t> f = {0x55, type};
    for (int k = 0; k < 4; ++k) {
        f.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(v[k]) & 0xFF));
        f.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(v[k]) >> 8));
    }
    unsigned sum = 0;
    for (std::uint8_t b : f)
        sum += b;
    f.push_back(static_cast<std::uint8_t>(sum & 0xFF));
    return f;
}

// Feeds `bytes` whole and byte by byte; both must give `want` samples equal.
static std::vector<RateSample> decode_both_ways(const char *proto, const std::vector<std::uint8_t> &bytes,
                                                DecoderStats *stats)
{
    auto whole = make_protocol_decoder(proto), bytewise = make_protocol_decoder(proto);
    std::vector<RateSample> a, b;
    whole->feed(bytes.data(), bytes.size(), a);
    for (std::uint8_t x : bytes)
        bytewise->feed(&x, 1, b);
    assert_int_equal(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int k = 0; k < 3; ++k)
            assert_true(a[i].rate[k] == b[i].rate[k]);
    *stats = whole->stats();
    assert_int_equal(stats->samples, bytewise->stats().samples);
    assert_int_equal(stats->checksum_errors, bytewise->stats().checksum_errors);
    return a;
}

static void test_vectornav(void **)
{
    std::string s = "garbage\xff\x01\n";
    s += vn_sentence("VNYMR,+010.5,-002.1,+000.3,+0.1,+0.2,+0.3,+0.01,-0.02,-9.81,+0.001234,-0.002000,+0.100000");
    s += "noise before $" + vn_sentence("VNIMU,+0.1,+0.2,+0.3,+0.01,-0.02,-9.81,-0.5,+0.25,+0.125,+25.1,+101.3").substr(1);
    std::string bad = vn_sentence("VNYMR,+010.5,-002.1,+000.3,+0.1,+0.2,+0.3,+0.01,-0.02,-9.81,+0.1,+0.2,+0.3");
    bad[8] = '9'; // corrupted in transit: checksum no longer matches
    s += bad;
    s += vn_sentence("VNQTN,+0.1,+0.2,+0.3,+0.9"); // another sentence, well formed
    s += vn_sentence("VNYMR,1,2,3");                 // right checksum, wrong field count
    std::vector<std::uint8_t> bytes(s.begin(), s.end());
    DecoderStats st;
    const auto out = decode_both_ways("vectornav", bytes, &st);
    assert_int_equal(out.size(), 2);
    assert_true(out[0].rate[0] == 0.001234 && out[0].rate[1] == -0.002 && out[0].rate[2] == 0.1);
    assert_true(out[1].rate[0] == -0.5 && out[1].rate[1] == 0.25 && out[1].rate[2] == 0.125);
    assert_int_equal(st.checksum_errors, 1);
    assert_int_equal(st.other_frames, 1);
    assert_int_equal(st.malformed, 1);
    assert_true(st.skipped_bytes > 0);
}

static void test_witmotion(void **)
{
    const std::int16_t g1[4] = {16384, -16384, 1, 2500}, g2[4] = {-32768, 32767, 5, 0}, acc[4] = {1, 2, 3, 4};
    std::vector<std::uint8_t> bytes = {0x00, 0x55, 0x13, 0x77}; // line noise, a false start (0x55 0x55 would be
    // a legal frame start, type 0x55 being the port-status frame: it would cost one checksum error)
    for (auto f : {wit_frame(0x52, g1), wit_frame(0x51, acc)})
        bytes.insert(bytes.end(), f.begin(), f.end());
    auto corrupt = wit_frame(0x52, g2);
    corrupt[5] ^= 0x40; // one flipped bit: checksum error
    bytes.insert(bytes.end(), corrupt.begin(), corrupt.end());
    auto good = wit_frame(0x52, g2);
    bytes.insert(bytes.end(), good.begin(), good.end());
    bytes.push_back(0x55); // a frame cut short at the end: no sample, no overrun
    bytes.push_back(0x52);
    DecoderStats st;
    const auto out = decode_both_ways("witmotion", bytes, &st);
    assert_int_equal(out.size(), 2);
    assert_true(out[0].rate[0] == 1000.0 && out[0].rate[1] == -1000.0 && out[0].rate[2] == 2000.0 / 32768.0);
    assert_true(out[1].rate[0] == -2000.0 && out[1].rate[1] == 32767 / 32768.0 * 2000.0 && out[1].rate[2] == 5 / 32768.0 * 2000.0);
    assert_int_equal(st.checksum_errors, 1);
    assert_int_equal(st.other_frames, 1);
}

// accel=1: the accelerometer beside the gyro. VectorNav: the sentences'
// accel fields (m/s^2). WitMotion: the 0x51 frame before each 0x52, value /
// 32768 x 16 g with g = 9.80665 m/s^2 (WT901 manual); a 0x52 with no fresh
// 0x51 gives no sample and counts as malformed.
static void test_protocol_accelerometers(void **)
{
    const ProtocolInfo *vn = find_protocol("vectornav"), *wit = find_protocol("witmotion");
    auto vnd = vn->make({{"accel", "1"}});
    assert_true(vnd->has_accel());
    const std::string s =
        vn_sentence("VNYMR,+010.5,-002.1,+000.3,+0.1,+0.2,+0.3,+0.01,-0.02,-9.81,+0.001234,-0.002000,+0.100000") +
        vn_sentence("VNIMU,+0.1,+0.2,+0.3,+0.5,-0.25,-9.80,-0.5,+0.25,+0.125,+25.1,+101.3");
    std::vector<RateSample> out;
    vnd->feed(reinterpret_cast<const std::uint8_t *>(s.data()), s.size(), out);
    assert_int_equal(out.size(), 2);
    assert_true(out[0].accel[0] == 0.01 && out[0].accel[1] == -0.02 && out[0].accel[2] == -9.81);
    assert_true(out[1].accel[0] == 0.5 && out[1].accel[1] == -0.25 && out[1].accel[2] == -9.80);
    assert_true(out[1].rate[0] == -0.5);

    auto wd = wit->make({{"accel", "1"}});
    assert_true(wd->has_accel());
    const std::int16_t acc[4] = {2048, -4096, 16384, 0}, g[4] = {16384, 0, -16384, 0};
    std::vector<std::uint8_t> bytes;
    for (auto f : {wit_frame(0x52, g), wit_frame(0x51, acc), wit_frame(0x52, g), wit_frame(0x52, g)})
        bytes.insert(bytes.end(), f.begin(), f.end());
    out.clear();
    wd->feed(bytes.data(), bytes.size(), out);
    assert_int_equal(out.size(), 1); // the first and the last 0x52 had no fresh 0x51
    assert_int_equal(wd->stats().malformed, 2);
    assert_true(out[0].accel[0] == 2048 / 32768.0 * 16.0 * 9.80665);
    assert_true(out[0].accel[1] == -4096 / 32768.0 * 16.0 * 9.80665);
    assert_true(out[0].accel[2] == 8.0 * 9.80665);
    assert_true(out[0].rate[0] == 1000.0 && out[0].rate[2] == -1000.0);
    bool threw = false;
    try {
        wit->make({{"accel", "yes"}});
    } catch (const Error &) {
        threw = true;
    }
    assert_true(threw);
    assert_false(make_protocol_decoder("witmotion")->has_accel());
}

static void test_ascii_lines(void **)
{
    const std::string s = "# t gx gy gz\n0.00 0.1 -0.2 0.3\r\n0.01 x 1 2\n0.02 1e-3 2e-3 3e-3\n" + std::string(5000, '9') +
                          "\n0.03 1 2\n0.04 4 5 6";
    std::vector<std::uint8_t> bytes(s.begin(), s.end());
    auto d = make_ascii_decoder(' ', {1, 2, 3});
    std::vector<RateSample> out;
    d->feed(bytes.data(), bytes.size(), out);
    assert_int_equal(out.size(), 2); // the last line has no newline yet
    assert_true(out[0].rate[0] == 0.1 && out[0].rate[1] == -0.2 && out[0].rate[2] == 0.3);
    assert_true(out[1].rate[2] == 3e-3);
    assert_int_equal(d->stats().malformed, 3); // "x", the overlong line, the short line
    const std::uint8_t nl = '\n';
    d->feed(&nl, 1, out);
    assert_int_equal(out.size(), 3);
    assert_null(make_protocol_decoder("nmea0183").get());
}

// The message of the invalid_argument Error f() throws ("" if none).
template <class F>
static std::string invalid_message(F f)
{
    try {
        f();
    } catch (const Error &e) {
        return e.kind() == ErrorKind::invalid_argument ? e.what() : "";
    }
    return "";
}

static void test_source_uris(void **)
{
    const SourceUri u = parse_source_uri("serial:/dev/ttyUSB0?baud=9600&proto=ascii&sep=tab&cols=3,4,5");
    assert_string_equal(u.scheme.c_str(), "serial");
    assert_string_equal(u.target.c_str(), "/dev/ttyUSB0");
    assert_int_equal(u.query.size(), 4);
    assert_string_equal(u.query.at("cols").c_str(), "3,4,5");
    assert_int_equal(u.unsigned_option("baud", 115200), 9600);
    assert_int_equal(u.unsigned_option("buffer", 256), 256);
    const SourceUri i = parse_source_uri("iio:2?rate=200.5");
    assert_true(i.positive_option("rate", 0.0) == 200.5);
    assert_true(i.positive_option("absent", 7.0) == 7.0);
    i.check_keys({"rate"});
    assert_non_null(strstr(invalid_message([] { parse_source_uri("mpu6050"); }).c_str(), "expected iio:NAME"));
    assert_non_null(strstr(invalid_message([] { parse_source_uri("iio:?rate=1"); }).c_str(), "nothing after"));
    assert_non_null(strstr(invalid_message([] { parse_source_uri("iio:0?rate"); }).c_str(), "\"rate\" is not key=value"));
    assert_non_null(strstr(invalid_message([] { parse_source_uri("iio:0?rate=inf").positive_option("rate", 0); }).c_str(),
                           "rate=inf: not a positive number"));
    assert_non_null(strstr(invalid_message([] { parse_source_uri("iio:0?buffer=1e3").unsigned_option("buffer", 1); }).c_str(),
                           "buffer=1e3: not a positive integer"));
    assert_non_null(strstr(invalid_message([] { parse_source_uri("iio:0?speed=1").check_keys({"rate"}); }).c_str(),
                           "unknown option \"speed\" for a iio source"));
    // Protocol options through the table: ascii's parser, pure code.
    const ProtocolInfo *ascii = find_protocol("ascii");
    assert_non_null(ascii);
    assert_non_null(ascii->make({{"sep", "tab"}, {"cols", "2,0,1"}}).get());
    assert_non_null(strstr(invalid_message([&] { ascii->make({{"sep", "pipe"}}); }).c_str(), "sep=pipe"));
    assert_string_equal(protocol_names().c_str(), "witmotion, vectornav or ascii");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_iio_type_strings), cmocka_unit_test(test_iio_layouts),
        cmocka_unit_test(test_vectornav),        cmocka_unit_test(test_witmotion),
        cmocka_unit_test(test_protocol_accelerometers),
        cmocka_unit_test(test_ascii_lines),      cmocka_unit_test(test_source_uris),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
