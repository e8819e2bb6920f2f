// gyrf batch's journal read back (batch_journal.hpp).
#include "batch_journal.hpp"

#include "imu_characterisation.hpp"
#include "bag_input.hpp"
#include "batch_lot.hpp"
#include "common.hpp"
#include "file_set.hpp"
#include "input.hpp"
#include "plot.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <climits>
#include <sys/file.h>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <poll.h>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace gyrf_tool::batch {

using nlohmann::json;

// Why a parsed journal line is not an entry this batch wrote ("" when it
// is one): every field read later has the type it was written with, so a
// hand-edited or foreign line cannot reach a type assertion.
std::string journal_entry_fault(const json &e)
{
    if (!e.is_object())
        return "not an object";
    for (const char *key : {"file", "unit", "options", "status"})
        if (!e.contains(key) || !e[key].is_string())
            return std::string("\"") + key + "\" is not a string";
    for (const char *key : {"size", "mtime_ns"})
        if (e.contains(key) && !e[key].is_null() && !e[key].is_number_integer())
            return std::string("\"") + key + "\" is not an integer";
    if (!e.contains("rows") || !e["rows"].is_array() || e["rows"].empty())
        return "\"rows\" is not a list of rows";
    for (const json &r : e["rows"]) {
        if (!r.is_object())
            return "a row is not an object";
        // Text columns are strings, every other one a number, a boolean or
        // null (the verdict columns are added after the journal, by the limits).
        static const std::set<std::string> text = {"unit", "file", "status", "reason", "axis", "sensor", "si_unit",
                                                   "warnings", "verdict", "verdict_reason", "outlier_terms"};
        for (const auto &[c, v] : r.items()) {
            if (text.count(c) ? !(v.is_string() || v.is_null()) : !(v.is_null() || v.is_number() || v.is_boolean()))
                return "a row's \"" + c + "\" is not a " + (text.count(c) ? "text" : "number");
        }
        for (const char *key : {"unit", "status", "axis", "sensor"})
            if (!r.contains(key) || !r[key].is_string())
                return std::string("a row's \"") + key + "\" is not a string";
    }
    if (!e.contains("curves") || !e["curves"].is_array())
        return "\"curves\" is not a list";
    for (const json &c : e["curves"]) {
        if (!c.is_object() || !c.contains("sensor") || !c["sensor"].is_string() || !c.contains("axis") ||
            !c["axis"].is_string() || !c.contains("tau") || !c["tau"].is_array() || !c.contains("dev") ||
            !c["dev"].is_array() || c["tau"].size() != c["dev"].size())
            return "a curve is not {sensor, axis, tau, dev}";
        for (const json &t : c["tau"])
            if (!t.is_number())
                return "a curve's tau is not numbers";
    }
    return "";
}

// The journal's entries by file (the last one of each file wins); a last
// line cut short by a kill is dropped with a note.
std::map<std::string, json> read_journal(const std::string &path, bool quiet)
{
    std::map<std::string, json> entries;
    std::ifstream f(path);
    std::string line;
    std::size_t n = 0;
    while (std::getline(f, line)) {
        ++n;
        json e = json::parse(line, nullptr, false);
        if (e.is_discarded()) {
            if (!quiet)
                std::cerr << "gyrf: " << printable(path) << ":" << n << ": an unfinished journal line (the batch was "
                          << "stopped while writing it, or its disk was full): that unit runs again\n";
            continue;
        }
        if (const std::string why = journal_entry_fault(e); !why.empty()) {
            if (!quiet)
                std::cerr << "gyrf: " << printable(path) << ":" << n << ": not a journal entry (" << why
                          << "): that unit runs again\n";
            continue;
        }
        const std::string file = e["file"].is_string() ? e["file"].get<std::string>() : "";
        entries[file] = std::move(e);
    }
    return entries;
}

} // namespace gyrf_tool::batch
