// The ULog reader against real PX4 logs from pyulog's own test suite
// (tests/fixtures/ulog, BSD-3-Clause) and two independent readers of them:
// pyulog itself (PX4's reference reader) and @foxglove/ulog (npm), whose
// outputs were written by gen/pyulog_expected.py and gen/foxglove_expected.mjs
// into expected/. Every subscription (name, instance, message count, first
// and last timestamp), every dropout and every IMU field value read back must
// equal both readers' exactly; copies cut short must read to their last
// whole message with a note, corrupt ones fail naming the offset.
#include "bag/ulog.hpp"
#include "bag/ulog_imu.hpp"
#include "util/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <csetjmp>

extern "C" {
#include <cmocka.h>
}

#include "fixture_files.hpp"

namespace bag = gyrf::core::bag;
using gyrf::core::Error;
using gyrf_test::read_file;
using gyrf_test::read_json;
using nlohmann::json;

namespace {

const std::string kDir = GYRF_ULOG_DIR;
const char *const kLogs[] = {"sample_log_small", "sample_appended_multiple", "sample_logging_tagged_and_default_params",
                             "fifo_small"};

// The log's subscriptions as the readers list them: [name, multi_id, count, first, last], sorted.
json subscriptions_of(const bag::UlogLog &log)
{
    std::vector<json> rows;
    for (const bag::UlogSubscription &s : log.subscriptions())
        if (s.messages > 0) // the readers list subscriptions that logged data
            rows.push_back(json::array({s.name, s.multi_id, s.messages, s.first_us, s.last_us}));
    std::sort(rows.begin(), rows.end());
    return rows;
}

void compare_with(const bag::UlogLog &log, const json &expected, const std::string &what)
{
    if (subscriptions_of(log) != expected["subscriptions"])
        fail_msg("%s: subscriptions differ from %s", what.c_str(), expected["reader"].get<std::string>().c_str());
    assert_int_equal(log.start_us(), expected["start_us"].get<std::uint64_t>());
    std::vector<int> dropouts;
    for (const bag::UlogDropout &d : log.dropouts())
        dropouts.push_back(d.duration_ms);
    if (json(dropouts) != expected["dropouts_ms"])
        fail_msg("%s: dropouts differ", what.c_str());
    std::size_t compared = 0;
    for (const auto &[key, fields] : expected["topics"].items()) {
        const std::size_t slash = key.rfind('/');
        const bag::UlogSubscription *s =
            log.find(key.substr(0, slash), static_cast<std::uint8_t>(std::stoi(key.substr(slash + 1))));
        if (!s)
            fail_msg("%s: no subscription %s", what.c_str(), key.c_str());
        const std::vector<bag::UlogMessage> &messages = log.messages(*s);
        for (const auto &[name, values] : fields.items()) {
            const bag::UlogField *f = s->format->field(name);
            if (!f)
                fail_msg("%s: %s has no field %s", what.c_str(), key.c_str(), name.c_str());
            assert_int_equal(values.size(), messages.size());
            for (std::size_t i = 0; i < messages.size(); ++i) {
                const double got = bag::UlogLog::value(*f, log.data(messages[i]));
                if (got != values[i].get<double>())
                    fail_msg("%s: %s.%s[%zu] = %.17g, %s reads %.17g", what.c_str(), key.c_str(), name.c_str(), i, got,
                             expected["reader"].get<std::string>().c_str(), values[i].get<double>());
                ++compared;
            }
        }
    }
    assert_true(compared > 1000);
}

void test_logs_equal_both_readers(void **)
{
    for (const char *name : kLogs) {
        const std::vector<std::uint8_t> bytes = read_file(kDir + "/" + name + ".ulg");
        const bag::UlogLog log({bytes.data(), bytes.size(), 0}, name);
        for (const char *reader : {"pyulog", "foxglove"})
            compare_with(log, read_json(kDir + "/expected/" + name + "." + reader + ".json"), name);
        assert_true(log.notes().empty());
    }
}

void test_info_and_flags(void **)
{
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/sample_log_small.ulg");
    const bag::UlogLog log({bytes.data(), bytes.size(), 0}, "small");
    const json expected = read_json(kDir + "/expected/sample_log_small.pyulog.json");
    for (const auto &[k, v] : expected["info"].items())
        if (v.is_string())
            assert_string_equal(log.info().at(k).c_str(), v.get<std::string>().c_str());
    assert_int_equal(log.parameters().size(), expected["parameters"].get<std::size_t>());
    for (const auto &[k, v] : expected["parameter_samples"].items())
        assert_true(log.parameters().at(k) == v.get<double>());
    const std::vector<std::uint8_t> appended = read_file(kDir + "/sample_appended_multiple.ulg");
    assert_true(bag::UlogLog({appended.data(), appended.size(), 0}, "appended").appended());
    assert_false(log.appended());
}

// Cut at many places: every cut reads to its last whole message, says so,
// and holds the messages before the cut, the same as the whole file's.
void test_cut_short(void **)
{
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/sample_log_small.ulg");
    const bag::UlogLog whole({bytes.data(), bytes.size(), 0}, "whole");
    const bag::UlogSubscription *sc = whole.find("sensor_combined", 0);
    assert_non_null(sc);
    for (std::size_t cut : {bytes.size() - 1, bytes.size() - 7, bytes.size() * 3 / 4, bytes.size() / 2}) {
        const bag::UlogLog part({bytes.data(), cut, 0}, "cut");
        bool said = false;
        for (const std::string &n : part.notes())
            said = said || n.find("cut at offset") != std::string::npos;
        assert_true(said);
        const bag::UlogSubscription *p = part.find("sensor_combined", 0);
        assert_non_null(p);
        const std::vector<bag::UlogMessage> &a = whole.messages(*sc), &b = part.messages(*p);
        assert_true(b.size() <= a.size() && b.size() > 0);
        for (std::size_t i = 0; i < b.size(); ++i)
            assert_int_equal(a[i].offset, b[i].offset);
        if (cut > bytes.size() - 8)
            assert_true(b.size() + 1 >= a.size());
    }
}

// The real appended log with what a logger cut off mid-message leaves before
// the first appended offset (a message header claiming 32767 bytes and a few
// of them), the flag bits' offsets moved by as much: the data reads as the
// original's, the torn message left out where the appended data begins.
void test_appended_after_a_torn_message(void **)
{
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/sample_appended_multiple.ulg");
    const bag::UlogLog original({bytes.data(), bytes.size(), 0}, "original");
    std::uint64_t offsets[3];
    std::memcpy(offsets, bytes.data() + 16 + 3 + 16, sizeof offsets);
    const std::uint8_t torn[] = {0xff, 0x7f, 'D', 1, 0, 9, 9, 9, 9, 9, 9, 9, 9};
    std::vector<std::uint8_t> bad(bytes.begin(), bytes.begin() + static_cast<long>(offsets[0]));
    bad.insert(bad.end(), std::begin(torn), std::end(torn));
    bad.insert(bad.end(), bytes.begin() + static_cast<long>(offsets[0]), bytes.end());
    for (std::uint64_t &o : offsets)
        o += sizeof torn;
    std::memcpy(bad.data() + 16 + 3 + 16, offsets, sizeof offsets);
    const bag::UlogLog log({bad.data(), bad.size(), 0}, "torn");
    assert_int_equal(subscriptions_of(log).size(), subscriptions_of(original).size());
    assert_true(subscriptions_of(log) == subscriptions_of(original));
    const bag::UlogSubscription *a = original.find("sensor_combined", 0), *b = log.find("sensor_combined", 0);
    const std::vector<bag::UlogMessage> &ma = original.messages(*a), &mb = log.messages(*b);
    assert_int_equal(ma.size(), mb.size());
    for (std::size_t i = 0; i < ma.size(); ++i)
        assert_memory_equal(original.data(ma[i]), log.data(mb[i]), ma[i].size);
}

// The IMU topics' samples in SI with ns stamps, against the fields the two
// readers read: sensor_combined as it is, sensor_gyro/N and sensor_accel/N
// at timestamp_sample, vehicle_imu/N's integrals divided by their times.
void test_imu_samples(void **)
{
    for (const char *name : kLogs) {
        const std::vector<std::uint8_t> bytes = read_file(kDir + "/" + name + ".ulg");
        const bag::UlogLog log({bytes.data(), bytes.size(), 0}, name);
        const json expected = read_json(kDir + "/expected/" + name + ".foxglove.json");
        const std::vector<bag::UlogImuTopic> topics = bag::ulog_imu_topics(log);
        std::size_t checked = 0;
        for (const auto &[key, fields] : expected["topics"].items()) {
            const std::size_t slash = key.rfind('/');
            const std::string base = key.substr(0, slash), instance = key.substr(slash + 1);
            const std::string topic = instance == "0" ? base : key;
            const bag::UlogImuTopic &t = bag::find_ulog_imu_topic(topics, topic + (instance == "0" ? "/0" : ""), name);
            std::vector<std::int64_t> ns;
            std::vector<double> g, a;
            bag::read_ulog_imu(log, t, name, ns, g, a);
            if (base == "sensor_gyro_fifo" || base == "sensor_accel_fifo") {
                // Sample i of a block of n: x[i] scale at timestamp_sample - (n - 1 - i) dt.
                std::size_t k = 0;
                for (std::size_t m = 0; m < fields["timestamp"].size(); ++m) {
                    const auto n = fields["samples"][m].get<std::size_t>();
                    const double ts = fields["timestamp_sample"][m].get<double>(), dt = fields["dt"][m].get<double>();
                    const double scale = fields["scale"][m].get<double>();
                    for (std::size_t i = 0; i < n; ++i, ++k) {
                        assert_int_equal(ns[k], std::llround((ts - static_cast<double>(n - 1 - i) * dt) * 1e3));
                        const std::vector<double> &v = base == "sensor_gyro_fifo" ? g : a;
                        for (int ax = 0; ax < 3; ++ax) {
                            const double e = fields[std::string(1, "xyz"[ax]) + "[" + std::to_string(i) + "]"][m].get<double>() * scale;
                            if (v[3 * k + static_cast<std::size_t>(ax)] != e)
                                fail_msg("%s %s sample %zu axis %d: %.17g, expected %.17g", name, key.c_str(), k, ax,
                                         v[3 * k + static_cast<std::size_t>(ax)], e);
                        }
                        ++checked;
                    }
                }
                assert_int_equal(ns.size(), k);
                assert_int_equal(t.samples, k);
                continue;
            }
            const std::size_t n = fields["timestamp"].size();
            assert_int_equal(ns.size(), n);
            assert_int_equal(t.samples, n);
            for (std::size_t i = 0; i < n; ++i) {
                double eg[3] = {0, 0, 0}, ea[3] = {0, 0, 0};
                std::int64_t et = 0;
                if (base == "sensor_combined") {
                    et = fields["timestamp"][i].get<std::int64_t>() * 1000;
                    for (int k = 0; k < 3; ++k) {
                        eg[k] = fields["gyro_rad[" + std::to_string(k) + "]"][i].get<double>();
                        ea[k] = fields["accelerometer_m_s2[" + std::to_string(k) + "]"][i].get<double>();
                    }
                } else if (base == "vehicle_imu") {
                    et = fields["timestamp_sample"][i].get<std::int64_t>() * 1000;
                    const double gdt = fields["delta_angle_dt"][i].get<double>() * 1e-6;
                    const double adt = fields["delta_velocity_dt"][i].get<double>() * 1e-6;
                    for (int k = 0; k < 3; ++k) {
                        eg[k] = fields["delta_angle[" + std::to_string(k) + "]"][i].get<double>() / gdt;
                        ea[k] = fields["delta_velocity[" + std::to_string(k) + "]"][i].get<double>() / adt;
                    }
                } else {
                    et = fields["timestamp_sample"][i].get<std::int64_t>() * 1000;
                    double *dst = base == "sensor_gyro" ? eg : ea;
                    dst[0] = fields["x"][i].get<double>();
                    dst[1] = fields["y"][i].get<double>();
                    dst[2] = fields["z"][i].get<double>();
                }
                assert_int_equal(ns[i], et);
                for (int k = 0; k < 3; ++k)
                    if (g[3 * i + k] != eg[k] || a[3 * i + k] != ea[k])
                        fail_msg("%s %s sample %zu axis %d: %.17g %.17g, expected %.17g %.17g", name, key.c_str(), i, k,
                                 g[3 * i + k], a[3 * i + k], eg[k], ea[k]);
                ++checked;
            }
        }
        assert_true(checked > 1000);
    }
    // The paired FIFOs: the gyro's stamps and values, the accelerometer's values.
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/fifo_small.ulg");
    const bag::UlogLog log({bytes.data(), bytes.size(), 0}, "fifo_small");
    const std::vector<bag::UlogImuTopic> topics = bag::ulog_imu_topics(log);
    std::vector<std::int64_t> tp, tg, ta;
    std::vector<double> gp, ap, gg, ag, ga, aa;
    bag::read_ulog_imu(log, bag::find_ulog_imu_topic(topics, "sensor_imu_fifo", "f"), "f", tp, gp, ap);
    bag::read_ulog_imu(log, bag::find_ulog_imu_topic(topics, "sensor_gyro_fifo", "f"), "f", tg, gg, ag);
    bag::read_ulog_imu(log, bag::find_ulog_imu_topic(topics, "sensor_accel_fifo", "f"), "f", ta, ga, aa);
    assert_int_equal(tp.size(), 2000);
    assert_true(tp == tg && gp == gg && ap == aa);
}

std::string error_of(const std::vector<std::uint8_t> &bytes)
{
    try {
        bag::UlogLog log({bytes.data(), bytes.size(), 0}, "bad.ulg");
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}

void test_corrupt_named_by_offset(void **)
{
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/sample_log_small.ulg");
    const bag::UlogLog log({bytes.data(), bytes.size(), 0}, "small");
    const bag::UlogMessage m = log.messages(*log.find("sensor_combined", 0))[10];
    std::vector<std::uint8_t> bad = bytes;
    bad[m.offset - 2] = 0xff; // the message's msg_id: never subscribed
    bad[m.offset - 1] = 0x7f;
    std::string e = error_of(bad);
    assert_true(e.find("bad.ulg: offset " + std::to_string(m.offset - 5)) == 0);
    assert_true(e.find("never subscribed") != std::string::npos);
    bad = bytes;
    bad[0] = 'X';
    assert_true(error_of(bad).find("not a ULog file") != std::string::npos);
    bad = bytes;
    bad[m.offset - 5] = static_cast<std::uint8_t>(m.size + 2 + 9); // a data size its format cannot have
    e = error_of(bad);
    assert_true(e.find("bad.ulg: offset " + std::to_string(m.offset - 5)) == 0 || e.find("offset") != std::string::npos);
}

} // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_logs_equal_both_readers),
        cmocka_unit_test(test_info_and_flags),
        cmocka_unit_test(test_cut_short),
        cmocka_unit_test(test_appended_after_a_torn_message),
        cmocka_unit_test(test_imu_samples),
        cmocka_unit_test(test_corrupt_named_by_offset),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
