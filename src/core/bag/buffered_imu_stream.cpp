#include "bag/buffered_imu_stream.hpp"

#include <algorithm>

namespace gyrf::core::bag {

BufferedImuStream::BufferedImuStream(TopicInfo info, bool has_accel, std::vector<std::int64_t> t_ns,
                                     std::vector<double> gyro, std::vector<double> accel,
                                     std::vector<std::string> notes)
    : info_(std::move(info)), has_accel_(has_accel), ns_(std::move(t_ns)), gyro_(std::move(gyro)),
      accel_(std::move(accel)), notes_(std::move(notes))
{
    for (std::size_t i = 1; i < ns_.size(); ++i) {
        out_of_order_ += ns_[i] < ns_[i - 1];
        duplicates_ += ns_[i] == ns_[i - 1];
    }
}

std::size_t BufferedImuStream::read(std::int64_t *t_ns, double *gyro, double *accel, std::size_t capacity,
                                    std::uint64_t *seq)
{
    const std::size_t n = std::min(capacity, ns_.size() - at_);
    std::copy_n(ns_.begin() + static_cast<std::ptrdiff_t>(at_), n, t_ns);
    std::copy_n(gyro_.begin() + static_cast<std::ptrdiff_t>(3 * at_), 3 * n, gyro);
    if (accel)
        std::copy_n(accel_.begin() + static_cast<std::ptrdiff_t>(3 * at_), 3 * n, accel);
    if (seq)
        for (std::size_t i = 0; i < n; ++i)
            seq[i] = at_ + i;
    at_ += n;
    // The counters cover what was handed out, as a bag's do.
    counters_.messages = at_;
    if (at_ == ns_.size()) {
        counters_.out_of_order = out_of_order_;
        counters_.duplicates = duplicates_;
    }
    return n;
}

} // namespace gyrf::core::bag
