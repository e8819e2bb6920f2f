// A gyro source opened from a URI: an IIO device (iio:NAME|N?rate=&
// buffer=&sysfs=&dev=), a serial port with one of the protocols of
// decode/protocols.hpp (serial:PATH?baud=&proto=&rate=, plus the protocol's
// own keys), or a recorded bag replayed (bag:PATH?topic=&field=&pace=).
// Reads hand out time-stamped samples, keeping what did not fit the
// caller's buffer for the next read. Not thread-safe.
#pragma once

#include "time/stamp_grid.hpp"

#include "source/decode/protocols.hpp"
#include "source/device/iio_device.hpp"
#include "source/device/serial_port.hpp"

#if GYRF_HAVE_BAGS
#include "bag/imu_reader.hpp"
#include "bag/open_bag.hpp"
#endif

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace gyrf::core {

struct SourceUri;

class Source {
public:
    // Throws Error: invalid_argument (a malformed URI, unknown kind, key or
    // protocol, a bad option value), io (no such device or port, permission,
    // not a serial port), with the message saying which.
    explicit Source(const std::string &uri);
    Source(const Source &) = delete;
    Source &operator=(const Source &) = delete;

    std::size_t axes() const { return axes_; }
    double rate_hz() const { return rate_; } // 0 for a serial port without rate=
    const char *unit() const { return unit_; }
    // Channel i: "gyro_x".."gyro_z", "accel_x".."accel_z"; its unit ("rad/s",
    // "deg/s", "input unit", "m/s^2"). i < axes().
    const std::string &channel_name(std::size_t i) const { return channel_names_.at(i); }
    const char *channel_unit(std::size_t i) const { return i >= gyro_axes_ ? "m/s^2" : unit_; }

    // Up to capacity samples: t_ns[i] in ns (IIO: the kernel's stamps; a bag:
    // the message stamps; serial: since opening), values[i * axes() + a].
    // Waits up to timeout_ms for the device only when nothing is pending (a
    // bag paced in real time: until its next sample is due). Throws Error(io)
    // when the device fails, Error(bad_data) for a message that does not decode.
    std::size_t read(std::int64_t *t_ns, double *values, std::size_t capacity, int timeout_ms);
    // True once a bag has handed out its last sample (never for devices).
    bool ended() const { return ended_; }

    // IIO: the driver's counters; a bag: the stamp grid's gaps and samples
    // missing over the stamps handed out so far (stamp_grid()).
    std::uint64_t gaps() const;
    std::uint64_t lost_samples() const;
    // The sample grid of the stamps handed out so far (the first
    // kStampsKept of them), refitted when more came since the last call:
    // O(n log n). Throws Error(bad_data) where no grid fits (a stamp that
    // goes back, a rate change), Error(not_enough_data) before two stamps.
    const StampGrid &stamp_grid() const;
    static constexpr std::size_t kStampsKept = std::size_t{1} << 23; // 64 MiB of stamps
    std::size_t stamps_kept() const { return kept_stamps_.size(); }
    std::uint64_t out_of_order() const;
    std::uint64_t duplicates() const;
    // A bag's notes (bag::ImuReader::notes): lines, '\n'-separated; "" for
    // devices and for a bag whose index agrees with what was read.
    std::string notes() const;
    DecoderStats decoder_stats() const { return decoder_ ? decoder_->stats() : DecoderStats{}; }

private:
    void stamp_serial(double arrival, std::size_t n);
    void open_bag(const SourceUri &u);
    std::size_t read_bag(std::int64_t *t_ns, double *values, std::size_t capacity, int timeout_ms);
    void count_gaps(const std::int64_t *t_ns, std::size_t n);
    void keep_stamps(const std::int64_t *t_ns, std::size_t n, const std::uint64_t *seq = nullptr);
    const StampGrid *bag_grid() const;

#if GYRF_HAVE_BAGS
    std::unique_ptr<bag::Container> bag_;
    std::unique_ptr<bag::ImuStream> imu_;
#endif
    bool realtime_ = false, ended_ = false;
    std::vector<std::int64_t> bag_t_;
    std::vector<double> bag_gyro_, bag_accel_;
    std::int64_t first_stamp_ = 0, last_bag_stamp_ = 0;
    std::uint64_t gaps_ = 0, lost_ = 0, handed_ = 0;
    std::vector<std::string> channel_names_;
    std::vector<std::int64_t> kept_stamps_; // handed out, up to kStampsKept
    std::vector<std::uint64_t> kept_seq_;   // their header.seq, for a bag type that has one
    std::vector<std::uint64_t> bag_seq_;
    mutable StampGrid grid_;
    mutable std::size_t grid_stamps_ = 0; // stamps grid_ was fitted to
    std::size_t gyro_axes_ = 3;

    std::unique_ptr<IioGyro> iio_;
    std::unique_ptr<SerialPort> port_;
    std::unique_ptr<ProtocolDecoder> decoder_;
    std::chrono::steady_clock::time_point opened_ = std::chrono::steady_clock::now();
    std::size_t axes_ = 3;
    double rate_ = 0.0;
    const char *unit_ = "rad/s";
    // Samples read but not yet handed out (the caller's capacity was smaller).
    std::deque<double> pending_t_, pending_v_;
    std::vector<double> t_buf_, v_buf_;
    std::vector<RateSample> samples_;
    // Serial time stamps (see stamp_serial): the previous sample's stamp (0,
    // the moment of opening, before the first), the first and the previous
    // read's arrivals, the index of the first read's last sample, the floor
    // (its stamp floor_at_ at sample index floor_k_), the samples stamped and
    // the largest read.
    double last_stamp_ = 0.0, first_arrival_ = -1.0, prev_arrival_ = 0.0, first_k_last_ = 0.0;
    double floor_at_ = 0.0, floor_k_ = 0.0;
    std::uint64_t stamped_ = 0, largest_read_ = 0;
};

} // namespace gyrf::core
