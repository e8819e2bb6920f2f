// gyrf batch's journal: one JSON line per finished unit beside the table,
// read back when a batch runs again (docs/fleet.md "Journal").
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <string>

namespace gyrf_tool::batch {

// Why a parsed journal line is not an entry this batch wrote ("" when it
// is one): every field read later has the type it was written with, so a
// hand-edited or foreign line cannot reach a type assertion.
std::string journal_entry_fault(const nlohmann::json &e);

// The journal's entries by file (the last one of each file wins); a last
// line cut short by a kill is dropped with a note; a line that is not an
// entry is said on stderr (unless quiet) and skipped.
std::map<std::string, nlohmann::json> read_journal(const std::string &path, bool quiet);

} // namespace gyrf_tool::batch
