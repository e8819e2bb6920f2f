// A Linux IIO gyro read through sysfs and its character device, with no
// library but libc: /sys/bus/iio/devices/iio:deviceN for the attributes and
// /dev/iio:deviceN for the buffer (both roots configurable, so tests point
// them at a fake tree and a FIFO). Kernel ABI: Documentation/ABI/testing/
// sysfs-bus-iio and Documentation/iio/iio_devbuf (buffer0/ and the legacy
// scan_elements/ + buffer/ layouts).
#pragma once

#include "source/decode/iio_scan.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core {

struct IioRoots {
    std::string sysfs = "/sys/bus/iio/devices";
    std::string dev = "/dev";
    // Opens the device node (default: open(2) read-only, non-blocking). A
    // seam for tests: the kernel's EBUSY (another reader holds the buffer)
    // cannot be produced by a FIFO.
    int (*open_node)(const char *path) = nullptr;
};

struct IioGyroInfo {
    std::string id;   // "iio:device0"
    std::string name; // the driver's name, e.g. "mpu6050"
    std::vector<std::string> axes;            // "x", "y", "z" present
    double sampling_frequency_hz = 0.0;       // 0 if not exposed
    std::string available_frequencies;        // as the kernel lists them
};

// Every IIO device with in_anglvel_* channels under roots.sysfs.
std::vector<IioGyroInfo> iio_list_gyros(const IioRoots &roots);

// One open gyro: buffer configured and enabled on open, restored on close.
class IioGyro {
public:
    // which: "N", "iio:deviceN" or the device name. rate_hz > 0 writes
    // sampling_frequency (an error if it is not writable). Errors: Error with
    // kind io (no such device, permission denied, busy: the message says which)
    // or bad_data (no gyro channel, a malformed type).
    // accel: also the accelerometer channels (in_accel_x/y/z, m/s^2 after
    // (raw + offset) x scale, the kernel's unit), after the gyro's; a device
    // without them is Error(bad_data).
    IioGyro(const IioRoots &roots, const std::string &which, double rate_hz = 0.0, unsigned buffer_length = 256,
            bool accel = false);
    ~IioGyro();
    IioGyro(const IioGyro &) = delete;
    IioGyro &operator=(const IioGyro &) = delete;

    std::size_t axes() const { return axes_.size(); }
    const std::vector<std::string> &axis_names() const { return info_.axes; } // gyro "x", "y", "z", in the order read
    const std::vector<std::string> &accel_axis_names() const { return accel_axes_; } // read after the gyro's
    const std::string &name() const { return info_.name; }
    double rate_hz() const { return rate_; }

    // Reads what is available (blocking up to timeout_ms, -1 = forever) into
    // t_s (seconds, from the timestamp channel, else the sample count / rate)
    // and values (axes() per sample, rad/s: (raw + offset) x scale). Returns
    // the samples read; 0 at timeout. Errors: io (short read, device gone).
    std::size_t read(std::vector<double> &t_s, std::vector<double> &values, int timeout_ms);

    std::uint64_t gaps() const { return gaps_; }       // timestamp steps over 1.5 periods
    std::uint64_t lost_samples() const { return lost_; }

private:
    struct Axis {
        IioElement element;
        double scale = 1.0, offset = 0.0;
    };
    void restore() noexcept;
    IioGyroInfo info_;
    std::string dir_, scan_dir_, buffer_dir_;
    std::vector<Axis> axes_; // the gyro's, then the accelerometer's
    std::vector<std::string> accel_axes_;
    IioElement stamp_;
    bool have_stamp_ = false;
    std::size_t scan_bytes_ = 0;
    double rate_ = 0.0;
    int fd_ = -1;
    std::vector<std::uint8_t> buf_;
    // Settings found on open, put back on close.
    std::vector<std::pair<std::string, std::string>> saved_;
    double last_t_ = -1.0;
    std::uint64_t count_ = 0, gaps_ = 0, lost_ = 0;
};

} // namespace gyrf::core
