// Numbers in parameter files and messages, written the same whatever the
// caller's locale: std::to_chars is defined as printf in the "C" locale, so a
// program that called setlocale(LC_NUMERIC, "de_DE") still writes "1.5e-05",
// which every YAML and JSON reader wants.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace gyrf::core {

// printf's %.<precision>e, %.<precision>g or %.<precision>f of v.
inline std::string scientific(double v, int precision = 6)
{
    char b[64];
    const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::scientific, precision);
    return std::string(b, r.ptr);
}
inline std::string general(double v, int precision = 6)
{
    char b[64];
    const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, precision);
    return std::string(b, r.ptr);
}
// The shortest text that reads back as v exactly (std::to_chars without a
// format): what a report's data attributes hold, so a reader compares exactly.
inline std::string shortest(double v)
{
    char b[64];
    const auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
}
inline std::string fixed(double v, int precision)
{
    char b[400];
    const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::fixed, precision);
    return std::string(b, r.ptr);
}

} // namespace gyrf::core
