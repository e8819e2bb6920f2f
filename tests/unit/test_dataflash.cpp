// The DataFlash reader against real ArduPilot logs (tests/fixtures/dataflash:
// pymavlink's own test log, LGPL-3.0; ArduPilot Methodic Configurator's
// backend test log, GPL-3.0-or-later) and a log written by gen/
// write_dataflash.py, each checked against what pymavlink's DFReader (the
// reference reader) read from it (expected/*.dfreader.json, written by
// gen/dfreader_expected.py). Every format, parameter, message count and IMU
// value read back must equal DFReader's exactly and every stamp to the
// microsecond; cut copies read to their last whole message with a note; bytes
// that start no message are skipped where DFReader skips them and said;
// corrupt definitions fail naming their offset.
#include "bag/dataflash.hpp"
#include "bag/dataflash_imu.hpp"
#include "util/error.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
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

const std::string kDir = GYRF_DATAFLASH_DIR;
const char *const kLogs[] = {"pymavlink_test.BIN", "methodic_backend_log_80k.bin", "gyr_acc_isb.bin"};

std::string error_of(const std::vector<std::uint8_t> &bytes)
{
    try {
        const bag::DataflashLog log({bytes.data(), bytes.size(), 0}, "bad.bin");
        const auto topics = bag::dataflash_imu_topics(log);
        (void)topics;
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}

void test_formats_parameters_counts(void **)
{
    for (const char *name : kLogs) {
        const std::vector<std::uint8_t> bytes = read_file(kDir + "/" + name);
        const bag::DataflashLog log({bytes.data(), bytes.size(), 0}, name);
        const json expected = read_json(kDir + "/expected/" + name + ".dfreader.json");
        for (const auto &[type, count] : expected["counts"].items()) {
            const bag::DataflashFormat *f = log.find(type);
            if (!f)
                fail_msg("%s: no format %s", name, type.c_str());
            // DFReader counts the FMT messages it read; the reader keeps the
            // formats they define, FMT's own one of them.
            if (type != "FMT" && log.messages(*f).size() != count.get<std::size_t>())
                fail_msg("%s: %zu %s messages, DFReader reads %zu", name, log.messages(*f).size(), type.c_str(),
                         count.get<std::size_t>());
        }
        for (const auto &[fname, def] : expected["formats"].items()) {
            const bag::DataflashFormat *f = log.find(fname);
            assert_non_null(f);
            assert_int_equal(f->type, def[0].get<int>());
            assert_int_equal(f->length, def[1].get<std::size_t>());
            assert_string_equal(f->format.c_str(), def[2].get<std::string>().c_str());
            std::string cols;
            for (const bag::DataflashField &c : f->fields)
                cols += (cols.empty() ? "" : ",") + c.name;
            assert_string_equal(cols.c_str(), def[3].get<std::string>().c_str());
        }
        assert_int_equal(log.parameters().size(), expected["parameters"].size());
        for (const auto &[k, v] : expected["parameters"].items())
            if (!(log.parameters().at(k) == v.get<double>()))
                fail_msg("%s: %s = %.9g, DFReader reads %.9g", name, k.c_str(), log.parameters().at(k), v.get<double>());
    }
}

// Every IMU sample of every topic: values exactly, stamps to the microsecond.
void test_imu_samples(void **)
{
    std::size_t compared = 0;
    for (const char *name : kLogs) {
        const std::vector<std::uint8_t> bytes = read_file(kDir + "/" + name);
        const bag::DataflashLog log({bytes.data(), bytes.size(), 0}, name);
        const json expected = read_json(kDir + "/expected/" + name + ".dfreader.json");
        const std::vector<bag::DataflashImuTopic> topics = bag::dataflash_imu_topics(log);
        std::map<std::string, const bag::DataflashImuTopic *> by_name;
        for (const bag::DataflashImuTopic &t : topics)
            by_name[t.name] = &t;
        std::size_t wanted = 0;
        for (const auto &[topic, d] : expected["topics"].items()) {
            ++wanted;
            if (!by_name.count(topic))
                fail_msg("%s: no topic %s", name, topic.c_str());
            std::vector<std::int64_t> ns;
            std::vector<double> gyro, accel;
            std::vector<std::string> notes;
            bag::read_dataflash_imu(log, *by_name[topic], name, ns, gyro, accel, notes);
            const json &stamps = d["SampleUS"].empty() ? d["TimeUS"] : d["SampleUS"];
            assert_int_equal(ns.size(), stamps.size());
            assert_int_equal(by_name[topic]->samples, stamps.size());
            for (std::size_t i = 0; i < ns.size(); ++i) {
                if (ns[i] != stamps[i].get<std::int64_t>() * 1000)
                    fail_msg("%s: %s[%zu] stamped %lld ns, DFReader %lld us", name, topic.c_str(), i,
                             static_cast<long long>(ns[i]), static_cast<long long>(stamps[i].get<std::int64_t>()));
                for (int a = 0; a < 3; ++a) {
                    if (!d["gyro"].empty() && gyro[3 * i + a] != d["gyro"][i][a].get<double>())
                        fail_msg("%s: %s[%zu] gyro %d = %.17g, DFReader %.17g", name, topic.c_str(), i, a,
                                 gyro[3 * i + a], d["gyro"][i][a].get<double>());
                    if (!d["accel"].empty() && accel[3 * i + a] != d["accel"][i][a].get<double>())
                        fail_msg("%s: %s[%zu] accel %d = %.17g, DFReader %.17g", name, topic.c_str(), i, a,
                                 accel[3 * i + a], d["accel"][i][a].get<double>());
                    ++compared;
                }
            }
        }
        for (const auto &[topic, d] : expected["isb"].items()) {
            ++wanted;
            if (!by_name.count(topic))
                fail_msg("%s: no topic %s", name, topic.c_str());
            std::vector<std::int64_t> ns;
            std::vector<double> gyro, accel;
            std::vector<std::string> notes;
            bag::read_dataflash_imu(log, *by_name[topic], name, ns, gyro, accel, notes);
            assert_int_equal(ns.size(), d["t_us"].size());
            const bool is_gyro = by_name[topic]->gyro;
            for (std::size_t i = 0; i < ns.size(); ++i) {
                if (std::abs(static_cast<double>(ns[i]) * 1e-3 - d["t_us"][i].get<double>()) > 1e-3)
                    fail_msg("%s: %s[%zu] stamped %lld ns, isb_extract %.3f us", name, topic.c_str(), i,
                             static_cast<long long>(ns[i]), d["t_us"][i].get<double>());
                for (int a = 0; a < 3; ++a) {
                    const double got = is_gyro ? gyro[3 * i + a] : accel[3 * i + a];
                    if (got != d["values"][i][a].get<double>())
                        fail_msg("%s: %s[%zu] axis %d = %.17g, DFReader / isb_extract %.17g", name, topic.c_str(), i,
                                 a, got, d["values"][i][a].get<double>());
                    ++compared;
                }
            }
        }
        // The pairs are the only topics DFReader's listing has no row for.
        std::size_t pairs = 0;
        for (const bag::DataflashImuTopic &t : topics)
            pairs += t.kind == bag::DataflashImuKind::pair;
        assert_int_equal(topics.size(), wanted + pairs);
    }
    assert_true(compared > 20000);
}

void test_device_ids_and_names(void **)
{
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/methodic_backend_log_80k.bin");
    const bag::DataflashLog log({bytes.data(), bytes.size(), 0}, "m");
    const auto topics = bag::dataflash_imu_topics(log);
    const json p = read_json(kDir + "/expected/methodic_backend_log_80k.bin.dfreader.json")["parameters"];
    const bag::DataflashImuTopic &imu1 = bag::find_dataflash_imu_topic(topics, "IMU/1", "m");
    assert_int_equal(imu1.device_id, p["INS_GYR2_ID"].get<std::uint32_t>());
    assert_int_equal(bag::find_dataflash_imu_topic(topics, "IMU/0", "m").device_id, p["INS_GYR_ID"].get<std::uint32_t>());
    // An older log's IMU2 by its own name too.
    const std::vector<std::uint8_t> old = read_file(kDir + "/pymavlink_test.BIN");
    const bag::DataflashLog old_log({old.data(), old.size(), 0}, "old");
    const auto old_topics = bag::dataflash_imu_topics(old_log);
    assert_string_equal(bag::find_dataflash_imu_topic(old_topics, "IMU2", "old").name.c_str(), "IMU/1");
    try {
        bag::find_dataflash_imu_topic(old_topics, "GYR", "old");
        fail_msg("an absent topic was found");
    } catch (const Error &e) {
        assert_true(std::string(e.what()).find("its IMU topics:\n  IMU  45 samples") != std::string::npos);
    }
}

// pymavlink's test log is cut at 64 KiB in the middle of a message; cut
// copies of the written log likewise: each reads every whole message before
// the cut and says where it was cut.
void test_cut_short(void **)
{
    {
        const std::vector<std::uint8_t> bytes = read_file(kDir + "/pymavlink_test.BIN");
        const bag::DataflashLog log({bytes.data(), bytes.size(), 0}, "test.BIN");
        assert_int_equal(log.notes().size(), 1);
        assert_true(log.notes()[0].find("test.BIN: cut at offset 65512 (AHR2, a message of 45 bytes, with 24 left)") == 0);
    }
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/gyr_acc_isb.bin");
    const bag::DataflashLog whole({bytes.data(), bytes.size(), 0}, "whole");
    const std::vector<std::uint64_t> &gyr = whole.messages(*whole.find("GYR"));
    for (std::size_t k : {std::size_t{5}, std::size_t{777}, std::size_t{1999}}) {
        const std::size_t cut = gyr[k] + 7; // inside GYR message k
        const bag::DataflashLog part({bytes.data(), cut, 0}, "part");
        assert_int_equal(part.messages(*part.find("GYR")).size(), k);
        bool said = false;
        for (const std::string &n : part.notes())
            said |= n.find("part: cut at offset " + std::to_string(gyr[k] - 3) + " (GYR, a message of 32 bytes") == 0;
        if (!said)
            fail_msg("cut at %zu: %s", cut, part.notes().empty() ? "no note" : part.notes().back().c_str());
    }
}

// The run of bytes the writer put between two messages: skipped where
// DFReader skips it ("Skipped 16 bad bytes in log at offset 63114") and said.
void test_bytes_that_start_no_message(void **)
{
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/gyr_acc_isb.bin");
    const bag::DataflashLog log({bytes.data(), bytes.size(), 0}, "w");
    assert_int_equal(log.skipped_bytes(), 16);
    assert_int_equal(log.notes().size(), 1);
    assert_true(log.notes()[0].find("w: 16 bytes in 1 run(s)") == 0);
    assert_true(log.notes()[0].find("(the first at offset 63114)") != std::string::npos);
}

void test_corrupt_named_by_offset(void **)
{
    const std::vector<std::uint8_t> bytes = read_file(kDir + "/gyr_acc_isb.bin");
    const bag::DataflashLog log({bytes.data(), bytes.size(), 0}, "w");
    const bag::DataflashFormat *imu = log.find("IMU");
    const std::size_t at = imu->defined_at;
    std::vector<std::uint8_t> bad = bytes;
    bad[at + 3 + 6 + 2] = '?'; // a format character that is no type
    std::string e = error_of(bad);
    assert_true(e.find("bad.bin: offset " + std::to_string(at) + ": FMT for IMU: format character '?'") == 0);
    bad = bytes;
    bad[at + 3 + 1] = 60; // a length its format does not make
    e = error_of(bad);
    assert_true(e.find("bad.bin: offset " + std::to_string(at) + ": FMT for IMU (type 163): length 60") == 0);
    bad = bytes;
    bad[0] = 0x00;
    assert_true(error_of(bad).find("bad.bin: offset 0: not a DataFlash log") == 0);
    bad = bytes;
    bad[at + 3 + 22] = 'X'; // a column name changed: still a valid format
    assert_true(error_of(bad).empty());
}

} // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_formats_parameters_counts),
        cmocka_unit_test(test_imu_samples),
        cmocka_unit_test(test_device_ids_and_names),
        cmocka_unit_test(test_cut_short),
        cmocka_unit_test(test_bytes_that_start_no_message),
        cmocka_unit_test(test_corrupt_named_by_offset),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
