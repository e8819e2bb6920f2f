// A fixture file's bytes and a fixture's JSON, for the reader tests (ULog,
// DataFlash); a missing file fails the test at once. Include after cmocka.h.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace gyrf_test {

inline std::vector<std::uint8_t> read_file(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    assert_true(f.good());
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), {});
}

inline nlohmann::json read_json(const std::string &path)
{
    std::ifstream f(path);
    assert_true(f.good());
    return nlohmann::json::parse(f);
}

} // namespace gyrf_test
