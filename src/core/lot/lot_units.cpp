#include "lot/lot_units.hpp"

#include "util/error.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

namespace gyrf::core::lot {

namespace {

bool ends_with(const std::string &s, const std::string &tail)
{
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool is_dir(const std::string &p)
{
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool is_bag_folder(const std::string &p)
{
    return ::access((p + "/metadata.yaml").c_str(), F_OK) == 0;
}

std::string real_path(const std::string &p)
{
    char real[PATH_MAX];
    return ::realpath(p.c_str(), real) ? std::string(real) : std::string();
}

} // namespace

std::string unit_name(std::string rel)
{
    if (ends_with(rel, ".gz"))
        rel.resize(rel.size() - 3);
    const std::size_t slash = rel.find_last_of('/'), dot = rel.find_last_of('.');
    if (dot != std::string::npos && dot != 0 && (slash == std::string::npos || dot > slash + 1))
        rel.resize(dot);
    return rel;
}

void UnitFinder::exclude(const std::string &path)
{
    const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.find_last_of('/'));
    const std::string real = real_path(dir.empty() ? "/" : dir);
    if (!real.empty())
        own_.insert(real + "/" + path.substr(path.find_last_of('/') + 1));
}

void UnitFinder::push(const std::string &path, const std::string &name)
{
    // Each file once, by its real path: two names of one file (a symlink,
    // "./") are one unit.
    const std::string real = real_path(path);
    const std::string key = real.empty() ? path : real;
    const auto [it, inserted] = seen_.emplace(key, path);
    if (!inserted) {
        if (it->second != path)
            notes_.push_back(path + " is " + it->second + " (the same file): characterised once");
        return;
    }
    seen_now_.push_back(key);
    units_.push_back({path, name});
}

// Every recording below dir, in name order: each regular file, and each ROS 2
// bag folder as one. Hidden entries and the batch's own outputs are left out.
// A directory is walked once by its identity (device, inode): a symlink back
// up (sub/up -> ..) is a loop, said once and not followed. Entries that are
// neither files nor directories (a FIFO, a device) are units too, and fail as
// what they are when read.
void UnitFinder::walk(const std::string &dir, const std::string &rel)
{
    struct stat ds {};
    if (::stat(dir.c_str(), &ds) == 0) {
        if (!walked_.insert({ds.st_dev, ds.st_ino}).second) {
            notes_.push_back(dir + ": a directory already walked (a symlink loop?): not walked again");
            return;
        }
        walked_now_.emplace_back(ds.st_dev, ds.st_ino);
    }
    DIR *d = ::opendir(dir.c_str());
    if (!d)
        fail(ErrorKind::io, dir + ": cannot read the directory: " + std::strerror(errno));
    std::vector<std::string> names;
    while (const dirent *e = ::readdir(d))
        if (e->d_name[0] != '.')
            names.emplace_back(e->d_name);
    ::closedir(d);
    std::sort(names.begin(), names.end());
    for (const std::string &n : names) {
        const std::string path = dir + "/" + n, r = rel.empty() ? n : rel + "/" + n;
        const std::string real = real_path(path);
        if (!real.empty() && own_.count(real))
            continue;
        if (is_dir(path)) {
            if (is_bag_folder(path))
                push(path, r);
            else
                walk(path, r);
        } else {
            push(path, unit_name(r));
        }
    }
}

void UnitFinder::read_list(const std::string &list)
{
    std::ifstream f(list == "-" ? "/dev/stdin" : list);
    if (!f)
        fail(ErrorKind::io, list + ": cannot read: " + std::strerror(errno));
    const std::string base = list.find('/') == std::string::npos ? "" : list.substr(0, list.find_last_of('/') + 1);
    std::string line;
    std::size_t existing = 0, listed = 0;
    while (std::getline(f, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
            line.pop_back();
        const std::size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos || line[start] == '#')
            continue;
        line = line.substr(start);
        const std::string path = line[0] == '/' ? line : base + line;
        existing += ::access(path.c_str(), F_OK) == 0;
        ++listed;
        push(path, unit_name(line));
    }
    if (listed > 0 && existing == 0)
        fail(ErrorKind::bad_data, list + ": none of its " + std::to_string(listed) +
                                      " lines names an existing file: give a directory, or a list of recordings' "
                                      "paths one per line (a recording itself is not a list)");
}

void UnitFinder::add(const std::string &input, bool as_recording)
{
    // A failed add leaves the list as it was (a list file that turns out to
    // be a recording, an unreadable folder deep in the tree).
    const std::size_t units = units_.size(), notes = notes_.size();
    walked_now_.clear();
    seen_now_.clear();
    try {
        add_input(input, as_recording);
    } catch (...) {
        units_.resize(units);
        notes_.resize(notes);
        for (const auto &d : walked_now_)
            walked_.erase(d);
        for (const std::string &k : seen_now_)
            seen_.erase(k);
        throw;
    }
}

void UnitFinder::add_input(const std::string &input, bool as_recording)
{
    if (is_dir(input) && !is_bag_folder(input)) {
        walk(input, "");
    } else if (as_recording) {
        // (A missing one too: it fails as what it is when read, as a list's can.)
        const std::string base = input.substr(input.find_last_of('/') == std::string::npos ? 0 : input.find_last_of('/') + 1);
        push(input, is_bag_folder(input) ? base : unit_name(base));
    } else if (input == "-" || ::access(input.c_str(), R_OK) == 0) {
        read_list(input);
    } else {
        fail(ErrorKind::io, input + ": no such directory or list file");
    }
}

} // namespace gyrf::core::lot
