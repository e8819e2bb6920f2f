// The recordings of a lot, as gyrf batch and gyrf.batch find them: every
// recording below a directory (a ROS 2 bag folder, holding metadata.yaml,
// as one), the paths of a list file, or one recording; each file once by its
// real path; the batch's own outputs left out. One walk for the C API
// (gyrf-lot.h's gyrf_lot_units_*), and through it the tool and the bindings.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace gyrf::core::lot {

struct LotUnit {
    std::string path; // as found: the directory or list's path joined with the entry's
    std::string name; // its path below the directory (or as listed) without the recording's extensions
};

class UnitFinder {
public:
    // A file the walk must not take for a unit (a batch's output or journal);
    // it need not exist yet (its directory's real path and its name).
    void exclude(const std::string &path);
    // A directory (walked), a list file (one path per line, '#' comments;
    // relative paths from the list's folder; "-" standard input) or, with
    // as_recording, one recording (taken as it is, even when missing: it
    // then fails when read, as a list's missing entry does). Throws Error: io
    // (no such directory or list file, an unreadable directory), bad_data (a
    // list none of whose lines names an existing file); the list is then as
    // it was before the call.
    void add(const std::string &input, bool as_recording);

    const std::vector<LotUnit> &units() const { return units_; }
    // What the walk said: a directory already walked (a symlink loop), a
    // file found twice under two names. One line each.
    const std::vector<std::string> &notes() const { return notes_; }

private:
    void add_input(const std::string &input, bool as_recording);
    void walk(const std::string &dir, const std::string &rel);
    void read_list(const std::string &list);
    void push(const std::string &path, const std::string &name);

    std::set<std::string> own_;
    std::set<std::pair<dev_t, ino_t>> walked_;
    std::map<std::string, std::string> seen_; // real path -> the unit's path
    std::vector<LotUnit> units_;
    std::vector<std::string> notes_;
    // What the add in progress inserted into walked_ and seen_, so that a
    // failed add is undone in the time it took (not by copying the list).
    std::vector<std::pair<dev_t, ino_t>> walked_now_;
    std::vector<std::string> seen_now_;
};

// A unit's name from its path below the lot (or as listed): without ".gz"
// and then the last extension.
std::string unit_name(std::string rel);

} // namespace gyrf::core::lot
