#include "file_set.hpp"

#include "common.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace gyrf_tool {

FileSet::~FileSet()
{
    for (const Pending &p : pending_)
        ::unlink(p.temp.c_str());
}

void FileSet::add(const std::string &path, const std::string &text)
{
    // "DIR/name.XXXXXX": mkstemp opens it O_CREAT | O_EXCL with mode 0600.
    std::string temp = path + ".XXXXXX";
    const int fd = ::mkstemp(temp.data());
    if (fd < 0)
        throw CommandError{1, path + ": cannot write: " + std::strerror(errno)};
    auto failed = [&](int e) {
        ::close(fd);
        ::unlink(temp.c_str());
        throw CommandError{1, path + ": cannot write: " + std::strerror(e)};
    };
    // The permissions an ordinary file of this user gets (mkstemp's are 0600).
    const mode_t mask = ::umask(0);
    ::umask(mask);
    if (::fchmod(fd, 0666 & ~mask) != 0)
        failed(errno);
    if (const int e = write_fully(fd, text); e != 0)
        failed(e);
    if (::fsync(fd) != 0)
        failed(errno);
    if (::close(fd) != 0) {
        const int e = errno;
        ::unlink(temp.c_str());
        throw CommandError{1, path + ": cannot write: " + std::strerror(e)};
    }
    pending_.push_back({path, temp});
}

void FileSet::commit()
{
    std::string replaced;
    for (std::size_t i = 0; i < pending_.size(); ++i) {
        const Pending &p = pending_[i];
        if (std::rename(p.temp.c_str(), p.path.c_str()) != 0) {
            const int e = errno;
            for (std::size_t j = i; j < pending_.size(); ++j)
                ::unlink(pending_[j].temp.c_str());
            pending_.clear();
            throw CommandError{1, p.path + ": cannot write: " + std::strerror(e) +
                                      (replaced.empty() ? "" : " (already replaced: " + replaced + ")")};
        }
        replaced += (replaced.empty() ? "" : ", ") + p.path;
    }
    pending_.clear();
}

int write_fully(int fd, const std::string &text)
{
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return w < 0 ? errno : ENOSPC;
        done += static_cast<std::size_t>(w);
    }
    return 0;
}

void write_whole_file(const std::string &path, const std::string &text)
{
    FileSet set;
    set.add(path, text);
    set.commit();
}

void check_report_target(const std::string &file)
{
    const auto ends = [&](const char *tail) { return file.size() > 5 && file.compare(file.size() - 5, 5, tail) == 0; };
    if (!file.empty() && !ends(".html") && !ends(".HTML"))
        throw CommandError{2, "--report " + file + ": the file name must end in .html"};
}

} // namespace gyrf_tool
