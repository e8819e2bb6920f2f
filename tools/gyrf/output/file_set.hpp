// Output files written whole or not at all: each file goes to a temp name
// in its own folder (created with mkstemp: O_EXCL, so a symlink planted at
// the temp name is never followed), is synced, and only when every file of
// the set was written are they renamed over their names. A failure (a full
// disk, a file size limit) leaves the earlier set as it was and no temp file
// behind.
#pragma once

#include <string>
#include <vector>

namespace gyrf_tool {

class FileSet {
public:
    FileSet() = default;
    FileSet(const FileSet &) = delete;
    FileSet &operator=(const FileSet &) = delete;
    ~FileSet(); // removes the temp files of a set not committed

    // Writes text to a temp file beside path. Throws CommandError{1} naming
    // path and the reason; the files added before stay pending.
    void add(const std::string &path, const std::string &text);
    // Renames every temp file over its name, in the order added. Throws
    // CommandError{1} when a rename fails (naming the files already replaced).
    void commit();

private:
    struct Pending {
        std::string path, temp;
    };
    std::vector<Pending> pending_;
};

// Writes all of text to fd, retrying short and interrupted writes: 0, or the
// errno of the write that failed (ENOSPC for a write of 0 bytes).
int write_fully(int fd, const std::string &text);

// One file, whole or not at all (a FileSet of one).
void write_whole_file(const std::string &path, const std::string &text);

// Checks a --report target before any work: "" (no report) passes, else the
// name must end in .html (or .HTML); CommandError (status 2) otherwise.
void check_report_target(const std::string &file);

} // namespace gyrf_tool
