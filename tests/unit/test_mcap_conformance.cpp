// The MCAP format's own conformance suite (tests/fixtures/mcap-conformance,
// 416 files written by the format's reference writer, @mcap/core): every file
// through gyrf_bag_topics, its topics, types and message counts as the
// file's .json expectation lists them (Channel records: topic and schema id;
// Schema records: the type's name, wherever they stand; Message records: the
// count per channel).
#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

namespace fs = std::filesystem;

namespace {

struct Expected {
    std::string topic, type;
    std::uint64_t messages = 0;
};

// The topics a conforming reader reports, from the expectation's records.
std::vector<Expected> expected_topics(const nlohmann::json &doc)
{
    std::map<std::string, std::string> schema_names; // id -> name
    std::map<std::string, std::pair<std::string, std::string>> channels; // id -> (topic, schema id)
    std::map<std::string, std::uint64_t> counts; // channel id -> messages
    for (const auto &rec : doc.at("records")) {
        std::map<std::string, nlohmann::json> f;
        for (const auto &kv : rec.at("fields"))
            f[kv.at(0).get<std::string>()] = kv.at(1);
        const std::string type = rec.at("type").get<std::string>();
        if (type == "Schema")
            schema_names[f.at("id").get<std::string>()] = f.at("name").get<std::string>();
        else if (type == "Channel")
            channels[f.at("id").get<std::string>()] = {f.at("topic").get<std::string>(), f.at("schema_id").get<std::string>()};
        else if (type == "Message")
            ++counts[f.at("channel_id").get<std::string>()];
    }
    std::vector<Expected> out;
    for (const auto &[id, ch] : channels) {
        Expected e;
        e.topic = ch.first;
        e.type = ch.second == "0" ? "" : schema_names.at(ch.second);
        e.messages = counts[id];
        out.push_back(e);
    }
    return out;
}

void test_every_file(void **)
{
    std::vector<fs::path> files;
    for (const auto &entry : fs::recursive_directory_iterator(GYRF_CONFORMANCE_DIR))
        if (entry.path().extension() == ".mcap")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::printf("# %zu conformance files\n", files.size());
    assert_int_equal(files.size(), 416);
    std::size_t failures = 0, with_topics = 0, summary_without_schemas = 0;
    for (const fs::path &file : files) {
        fs::path expectation = file;
        expectation.replace_extension(".json");
        std::ifstream in(expectation);
        const std::vector<Expected> want = expected_topics(nlohmann::json::parse(in));
        size_t count = 0;
        gyrf_status st = gyrf_bag_topics(file.c_str(), nullptr, 0, &count, nullptr);
        std::vector<gyrf_bag_topic> got(count);
        for (auto &t : got)
            t.struct_size = sizeof t;
        if (st == GYRF_OK && count > 0)
            st = gyrf_bag_topics(file.c_str(), got.data(), got.size(), &count, nullptr);
        bool ok = st == GYRF_OK && got.size() == want.size();
        for (std::size_t i = 0; ok && i < want.size(); ++i) {
            const auto it = std::find_if(got.begin(), got.end(), [&](const gyrf_bag_topic &t) { return want[i].topic == t.name; });
            ok = it != got.end() && want[i].type == it->type && want[i].messages == it->messages;
        }
        with_topics += !want.empty();
        const std::string name = file.filename().string();
        summary_without_schemas += name.find("-rch") != std::string::npos && name.find("-rsh") == std::string::npos;
        if (!ok) {
            ++failures;
            std::printf("# FAIL %s: status %d (%s)", name.c_str(), st, st ? gyrf_source_open_error() : "");
            for (const auto &t : got)
                std::printf("; got %s [%s] %llu", t.name, t.type, static_cast<unsigned long long>(t.messages));
            for (const auto &e : want)
                std::printf("; want %s [%s] %llu", e.topic.c_str(), e.type.c_str(), static_cast<unsigned long long>(e.messages));
            std::printf("\n");
        }
    }
    std::printf("# %zu files with topics, %zu whose summary repeats channels but not schemas; %zu failures\n", with_topics,
                summary_without_schemas, failures);
    assert_int_equal(failures, 0);
}

} // namespace

int main()
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_every_file)};
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
