#include "source/device/iio_device.hpp"

#include "util/error.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gyrf::core {

namespace {

bool exists(const std::string &p)
{
    struct stat st;
    return ::stat(p.c_str(), &st) == 0;
}

// A sysfs attribute's text without its newline; false if unreadable.
bool read_attr(const std::string &path, std::string &out)
{
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return false;
    char buf[4096];
    const ssize_t n = ::read(fd, buf, sizeof buf - 1);
    ::close(fd);
    if (n < 0)
        return false;
    out.assign(buf, static_cast<std::size_t>(n));
    while (!out.empty() && (out.back() == '\n' || out.back() == ' '))
        out.pop_back();
    return true;
}

std::string errno_text(int e)
{
    switch (e) {
    case EBUSY: return "device busy (another reader has the buffer)";
    case EACCES:
    case EPERM: return "permission denied (run as root or add a udev rule)";
    case ENOENT:
    case ENODEV: return "no such device";
    default: return std::strerror(e);
    }
}

void write_attr(const std::string &path, const std::string &value)
{
    const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0)
        fail(ErrorKind::io, path + ": " + errno_text(errno));
    const std::string v = value + "\n";
    const ssize_t n = ::write(fd, v.data(), v.size());
    const int e = errno;
    ::close(fd);
    if (n != static_cast<ssize_t>(v.size()))
        fail(ErrorKind::io, path + ": cannot write \"" + value + "\": " + errno_text(e));
}

double number_attr(const std::string &path, double fallback)
{
    std::string s;
    if (!read_attr(path, s))
        return fallback;
    char *end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    return end != s.c_str() && std::isfinite(v) ? v : fallback;
}

// A calibration attribute (_scale, _offset): absent is `fallback` (the IIO ABI:
// no _scale means the raw value is already in the channel's unit); present, it
// must be one finite number, or the samples would be labelled with a unit they
// are not in.
double calibration_attr(const std::string &path, double fallback)
{
    std::string s;
    if (!exists(path))
        return fallback;
    if (!read_attr(path, s))
        fail(ErrorKind::io, path + ": unreadable");
    char *end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end == s.c_str() || *end != '\0' || !std::isfinite(v))
        fail(ErrorKind::bad_data, path + ": \"" + s.substr(0, 40) + "\" is not a finite number");
    return v;
}

// A scan element's _index: a decimal integer below 2^31 (the kernel's are
// small), nothing else on the line.
unsigned index_attr(const std::string &path, const std::string &text)
{
    if (text.empty() || text.size() > 10 || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
        fail(ErrorKind::bad_data, path + ": \"" + text.substr(0, 40) + "\" is not a scan index");
    const unsigned long v = std::strtoul(text.c_str(), nullptr, 10);
    if (v > 0x7fffffffUL)
        fail(ErrorKind::bad_data, path + ": " + text + " is not a scan index");
    return static_cast<unsigned>(v);
}

std::vector<std::string> list_dir(const std::string &path)
{
    std::vector<std::string> out;
    if (DIR *d = ::opendir(path.c_str())) {
        while (dirent *e = ::readdir(d))
            if (e->d_name[0] != '.')
                out.emplace_back(e->d_name);
        ::closedir(d);
    }
    std::sort(out.begin(), out.end());
    return out;
}

IioGyroInfo describe(const std::string &sysfs, const std::string &id)
{
    IioGyroInfo g;
    g.id = id;
    const std::string dir = sysfs + "/" + id;
    read_attr(dir + "/name", g.name);
    for (const char *axis : {"x", "y", "z"})
        if (exists(dir + "/in_anglvel_" + std::string(axis) + "_raw"))
            g.axes.emplace_back(axis);
    g.sampling_frequency_hz = number_attr(dir + "/sampling_frequency", number_attr(dir + "/in_anglvel_sampling_frequency", 0.0));
    if (!read_attr(dir + "/sampling_frequency_available", g.available_frequencies))
        read_attr(dir + "/in_anglvel_sampling_frequency_available", g.available_frequencies);
    return g;
}

} // namespace

std::vector<IioGyroInfo> iio_list_gyros(const IioRoots &roots)
{
    struct stat st;
    if (::stat(roots.sysfs.c_str(), &st) != 0)
        fail(ErrorKind::io, roots.sysfs + ": " + std::strerror(errno));
    if (!S_ISDIR(st.st_mode))
        fail(ErrorKind::io, roots.sysfs + ": not a folder");
    std::vector<IioGyroInfo> out;
    for (const std::string &id : list_dir(roots.sysfs))
        if (id.compare(0, 10, "iio:device") == 0) {
            IioGyroInfo g = describe(roots.sysfs, id);
            if (!g.axes.empty())
                out.push_back(std::move(g));
        }
    return out;
}

IioGyro::IioGyro(const IioRoots &roots, const std::string &which, double rate_hz, unsigned buffer_length, bool accel)
{
    // Resolve the device: an index, an id, or a name.
    std::string id;
    if (!which.empty() && std::all_of(which.begin(), which.end(), [](char c) { return c >= '0' && c <= '9'; }))
        id = "iio:device" + which;
    else if (which.compare(0, 10, "iio:device") == 0)
        id = which;
    else
        for (const std::string &d : list_dir(roots.sysfs)) {
            std::string name;
            if (d.compare(0, 10, "iio:device") == 0 && read_attr(roots.sysfs + "/" + d + "/name", name) && name == which) {
                id = d;
                break;
            }
        }
    if (buffer_length < 1)
        fail(ErrorKind::invalid_argument, "buffer=0: the buffer needs at least 1 scan");
    if (id.empty() || !exists(roots.sysfs + "/" + id))
        fail(ErrorKind::io, "IIO device \"" + which + "\": no such device under " + roots.sysfs);
    dir_ = roots.sysfs + "/" + id;
    info_ = describe(roots.sysfs, id);
    if (info_.axes.empty())
        fail(ErrorKind::bad_data, "IIO device " + id + " (" + info_.name + ") has no gyro channels (in_anglvel_*)");
    // buffer0/ (kernel >= 5.11) or the legacy scan_elements/ + buffer/.
    if (exists(dir_ + "/buffer0/enable")) {
        scan_dir_ = buffer_dir_ = dir_ + "/buffer0";
    } else if (exists(dir_ + "/scan_elements") && exists(dir_ + "/buffer/enable")) {
        scan_dir_ = dir_ + "/scan_elements";
        buffer_dir_ = dir_ + "/buffer";
    } else {
        fail(ErrorKind::unsupported, "IIO device " + id + " has no buffer (no buffer0/ or scan_elements/)");
    }
    // Save what we change, so close puts it back.
    auto save = [&](const std::string &path) {
        std::string v;
        if (read_attr(path, v))
            saved_.emplace_back(path, v);
    };
    save(buffer_dir_ + "/enable");
    try {
        write_attr(buffer_dir_ + "/enable", "0"); // scan elements can change only with the buffer off
        if (rate_hz > 0.0) {
            const std::string f = exists(dir_ + "/sampling_frequency") ? dir_ + "/sampling_frequency"
                                                                      : dir_ + "/in_anglvel_sampling_frequency";
            save(f);
            char v[64];
            std::snprintf(v, sizeof v, "%.9g", rate_hz);
            write_attr(f, v);
        }
        save(buffer_dir_ + "/length");
        write_attr(buffer_dir_ + "/length", std::to_string(buffer_length));
        // One channel of kind "anglvel" (rad/s) or "accel" (m/s^2): enabled, its
        // element and its calibration (per-axis attribute, else the shared one).
        auto add_axis = [&](const std::string &kind, const std::string &a) {
            const double shared_scale = calibration_attr(dir_ + "/in_" + kind + "_scale", 1.0);
            const double shared_offset = calibration_attr(dir_ + "/in_" + kind + "_offset", 0.0);
            const std::string base = scan_dir_ + "/in_" + kind + "_" + a;
            save(base + "_en");
            write_attr(base + "_en", "1");
            std::string type, index;
            if (!read_attr(base + "_type", type) || !read_attr(base + "_index", index))
                fail(ErrorKind::bad_data, base + "_type/_index: unreadable");
            Axis ax;
            ax.element.index = index_attr(base + "_index", index);
            ax.element.type = parse_iio_type(type);
            ax.scale = calibration_attr(dir_ + "/in_" + kind + "_" + a + "_scale", shared_scale);
            ax.offset = calibration_attr(dir_ + "/in_" + kind + "_" + a + "_offset", shared_offset);
            // Every raw value the element can hold must convert to a finite
            // rate, and a zero scale would record zeros.
            const double raw_max = std::ldexp(1.0, static_cast<int>(ax.element.type.bits));
            if (ax.scale == 0.0 || !std::isfinite((raw_max + std::abs(ax.offset)) * ax.scale))
            {
                char why[160];
                std::snprintf(why, sizeof why, "%s: scale %.6g with offset %.6g: raw values would not convert to finite nonzero values",
                              ("in_" + kind + "_" + a).c_str(), ax.scale, ax.offset);
                fail(ErrorKind::bad_data, why);
            }
            axes_.push_back(ax);
        };
        for (const std::string &a : info_.axes)
            add_axis("anglvel", a);
        if (accel) {
            for (const char *a : {"x", "y", "z"})
                if (exists(scan_dir_ + "/in_accel_" + std::string(a) + "_en")) {
                    add_axis("accel", a);
                    accel_axes_.push_back(a);
                }
            if (accel_axes_.empty())
                fail(ErrorKind::bad_data, "IIO device " + id + " (" + info_.name + "): accel=1, but it has no "
                                                                                  "accelerometer channels (in_accel_*)");
        }
        if (exists(scan_dir_ + "/in_timestamp_en")) {
            save(scan_dir_ + "/in_timestamp_en");
            write_attr(scan_dir_ + "/in_timestamp_en", "1");
            std::string type, index;
            if (read_attr(scan_dir_ + "/in_timestamp_type", type) && read_attr(scan_dir_ + "/in_timestamp_index", index)) {
                stamp_.index = index_attr(scan_dir_ + "/in_timestamp_index", index);
                stamp_.type = parse_iio_type(type);
                have_stamp_ = true;
            }
        }
        // The layout covers every enabled element, ours and any others left on.
        std::vector<IioElement> all;
        std::vector<std::string> seen;
        for (const std::string &f : list_dir(scan_dir_)) {
            if (f.size() < 3 || f.compare(f.size() - 3, 3, "_en") != 0)
                continue;
            const std::string base = scan_dir_ + "/" + f.substr(0, f.size() - 3);
            if (number_attr(scan_dir_ + "/" + f, 0.0) != 1.0)
                continue;
            std::string type, index;
            if (!read_attr(base + "_type", type) || !read_attr(base + "_index", index))
                fail(ErrorKind::bad_data, base + "_type/_index: unreadable");
            all.push_back({index_attr(base + "_index", index), parse_iio_type(type), 0});
        }
        scan_bytes_ = iio_layout(all);
        for (Axis &ax : axes_)
            for (const IioElement &e : all)
                if (e.index == ax.element.index)
                    ax.element.offset = e.offset;
        for (const IioElement &e : all)
            if (have_stamp_ && e.index == stamp_.index)
                stamp_.offset = e.offset;
        rate_ = rate_hz > 0.0 ? rate_hz : info_.sampling_frequency_hz;
        write_attr(buffer_dir_ + "/enable", "1");
        const std::string node = roots.dev + "/" + id;
        fd_ = roots.open_node ? roots.open_node(node.c_str()) : ::open(node.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
        if (fd_ < 0)
            fail(ErrorKind::io, node + ": " + errno_text(errno));
        // A character device (a FIFO stands in for one in tests and
        // simulators); a regular file would read as endless end-of-file.
        struct stat st;
        if (::fstat(fd_, &st) != 0 || !(S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)))
            fail(ErrorKind::io, node + ": not a character device");
    } catch (...) {
        restore();
        throw;
    }
    buf_.resize(scan_bytes_ * 64);
}

IioGyro::~IioGyro() { restore(); }

void IioGyro::restore() noexcept
{
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
    // Buffer off first, then the saved values in reverse (enable last).
    auto put = [](const std::string &path, const std::string &v) {
        const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
        if (fd >= 0) {
            const std::string line = v + "\n";
            (void)!::write(fd, line.data(), line.size());
            ::close(fd);
        }
    };
    if (!buffer_dir_.empty())
        put(buffer_dir_ + "/enable", "0");
    for (auto it = saved_.rbegin(); it != saved_.rend(); ++it)
        put(it->first, it->second);
    saved_.clear();
}

std::size_t IioGyro::read(std::vector<double> &t_s, std::vector<double> &values, int timeout_ms)
{
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR)
        return 0; // a signal: the caller decides whether to stop
    if (r < 0)
        fail(ErrorKind::io, "IIO " + info_.id + ": poll: " + std::strerror(errno));
    if (r == 0)
        return 0;
    const ssize_t n = ::read(fd_, buf_.data(), buf_.size());
    if (n < 0) {
        if (errno == EAGAIN || errno == EINTR)
            return 0;
        fail(ErrorKind::io, "IIO " + info_.id + ": read: " + errno_text(errno));
    }
    if (n == 0) {
        if (p.revents & (POLLHUP | POLLERR))
            fail(ErrorKind::io, "IIO " + info_.id + ": the device went away");
        return 0;
    }
    if (static_cast<std::size_t>(n) % scan_bytes_ != 0)
        fail(ErrorKind::io, "IIO " + info_.id + ": short read (" + std::to_string(n) + " bytes, scans are " +
                                std::to_string(scan_bytes_) + ")");
    const std::size_t scans = static_cast<std::size_t>(n) / scan_bytes_;
    for (std::size_t s = 0; s < scans; ++s) {
        const std::uint8_t *scan = buf_.data() + s * scan_bytes_;
        double t = rate_ > 0.0 ? static_cast<double>(count_) / rate_ : static_cast<double>(count_);
        if (have_stamp_)
            t = iio_value(scan, stamp_) * 1e-9; // ns
        if (have_stamp_ && last_t_ >= 0.0 && rate_ > 0.0) {
            const double steps = (t - last_t_) * rate_;
            if (steps > 1.5) {
                ++gaps_;
                lost_ += static_cast<std::uint64_t>(std::llround(steps)) - 1;
            }
        }
        last_t_ = t;
        ++count_;
        t_s.push_back(t);
        for (const Axis &ax : axes_)
            values.push_back((iio_value(scan, ax.element) + ax.offset) * ax.scale);
    }
    return scans;
}

} // namespace gyrf::core
