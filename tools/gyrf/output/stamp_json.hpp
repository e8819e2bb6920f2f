// The time stamps' figures as JSON, the library's form (gyrf_stamp_quality_json)
// for `gyrf info --json` and every command's JSON (key "stamps"): null for a
// recording without stamps.
#pragma once

#include "input.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace gyrf_tool {

inline nlohmann::json stamp_json(const Recording &r)
{
    const gyrf_stamp_quality &q = r.stamp_quality;
    if (q.struct_size == 0)
        return nullptr;
    // The library's one form of it (gyrf_stamp_quality_json).
    std::size_t length = 0;
    gyrf_stamp_quality_json(&q, nullptr, 0, &length);
    std::string text(length + 1, '\0');
    gyrf_stamp_quality_json(&q, text.data(), text.size(), &length);
    text.resize(length);
    return nlohmann::json::parse(text);
}

// j with "stamps" added (a one-axis result).
inline nlohmann::json with_stamps(nlohmann::json j, const Recording &r)
{
    j["stamps"] = stamp_json(r);
    return j;
}

} // namespace gyrf_tool
