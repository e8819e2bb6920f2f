#include "source/source.hpp"
#include "util/ns_math.hpp"

#include "source/decode/source_uri.hpp"
#include "util/error.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

namespace gyrf::core {

Source::Source(const std::string &text)
{
    const SourceUri u = parse_source_uri(text);
    if (u.scheme == "iio") {
        u.check_keys({"rate", "buffer", "sysfs", "dev", "accel"});
        IioRoots roots;
        if (u.query.count("sysfs"))
            roots.sysfs = u.query.at("sysfs");
        if (u.query.count("dev"))
            roots.dev = u.query.at("dev");
        const unsigned accel = u.unsigned_option("accel", 0);
        if (accel > 1)
            fail(ErrorKind::invalid_argument, u.text + ": accel=" + std::to_string(accel) + " (0 or 1)");
        iio_ = std::make_unique<IioGyro>(roots, u.target, u.positive_option("rate", 0.0), u.unsigned_option("buffer", 256),
                                         accel == 1);
        axes_ = iio_->axes();
        rate_ = iio_->rate_hz();
        unit_ = "rad/s";
    } else if (u.scheme == "serial") {
        const auto proto = u.query.find("proto");
        if (proto == u.query.end())
            fail(ErrorKind::invalid_argument, "serial source: proto= is required (" + protocol_names() + ")");
        const ProtocolInfo *info = find_protocol(proto->second);
        if (info == nullptr)
            fail(ErrorKind::invalid_argument, "unknown protocol \"" + proto->second + "\" (" + protocol_names() + ")");
        u.check_keys({"baud", "proto", "rate"}, info->options);
        rate_ = u.positive_option("rate", 0.0);
        ProtocolOptions options;
        for (const char *const *k = info->options; *k; ++k)
            if (const auto it = u.query.find(*k); it != u.query.end())
                options[*k] = it->second;
        decoder_ = info->make(options);
        port_ = std::make_unique<SerialPort>(u.target, u.unsigned_option("baud", 115200));
        unit_ = decoder_->unit();
        axes_ = decoder_->has_accel() ? 6 : 3;
    } else if (u.scheme == "bag") {
        open_bag(u);
        return;
    } else {
        fail(ErrorKind::invalid_argument, "unknown source kind \"" + u.scheme + "\" (iio, serial or bag)");
    }
    gyro_axes_ = iio_ ? iio_->axis_names().size() : axes_ == 6 ? 3 : axes_;
    static const char *const kLetters[] = {"x", "y", "z"};
    for (std::size_t a = 0; a < gyro_axes_; ++a)
        channel_names_.push_back("gyro_" + (iio_ ? iio_->axis_names().at(a) : std::string(kLetters[a])));
    for (std::size_t a = gyro_axes_; a < axes_; ++a)
        channel_names_.push_back("accel_" + (iio_ ? iio_->accel_axis_names().at(a - gyro_axes_)
                                                  : std::string(kLetters[a - gyro_axes_])));
}

// bag:PATH?topic=NAME|topic_index=N&field=PATH&pace=fast|realtime: the topic's samples in
// file order, gyro x, y, z (rad/s, as ROS messages carry them) then, when the
// type has one, accelerometer x, y, z (m/s^2).
void Source::open_bag(const SourceUri &u)
{
#if GYRF_HAVE_BAGS
    u.check_keys({"topic", "topic_index", "field", "pace"});
    const auto get = [&](const char *key) {
        const auto it = u.query.find(key);
        return it == u.query.end() ? std::string() : it->second;
    };
    const std::string pace = get("pace");
    if (!pace.empty() && pace != "fast" && pace != "realtime")
        fail(ErrorKind::invalid_argument, u.text + ": pace=" + pace + " (fast or realtime)");
    realtime_ = pace == "realtime";
    if (u.target.empty())
        fail(ErrorKind::invalid_argument, u.text + ": no bag path");
    bag_ = bag::open_bag(u.target);
    std::string topic = get("topic");
    if (const std::string index = get("topic_index"); !index.empty()) {
        // The topic by its place in gyrf_bag_topics' list: names a URI cannot
        // carry (a NUL, over 255 bytes) stay reachable.
        char *end = nullptr;
        const unsigned long long i = std::strtoull(index.c_str(), &end, 10);
        const auto &topics = bag_->topics();
        if (!topic.empty() || index[0] == '-' || *end != '\0' || i >= topics.size())
            fail(ErrorKind::invalid_argument, u.text + ": topic_index=" + index + " (0 to " +
                                                  std::to_string(topics.size()) + " - 1, and without topic=)");
        topic = topics[static_cast<std::size_t>(i)].name;
    }
    imu_ = bag::open_imu_stream(*bag_, topic, get("field"));
    gyro_axes_ = 3;
    axes_ = imu_->has_accel() ? 6 : 3;
    unit_ = "rad/s";
    for (const char *n : {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"})
        if (channel_names_.size() < axes_)
            channel_names_.push_back(n);
    const bag::TopicInfo &t = imu_->topic();
    if (t.messages > 1 && t.last_ns > t.first_ns)
        rate_ = static_cast<double>(t.messages - 1) * 1e9 / ns_difference(t.last_ns, t.first_ns);
#else
    fail(ErrorKind::unsupported, u.text + ": this libgyrf was built without bag readers");
#endif
}

void Source::keep_stamps(const std::int64_t *t_ns, std::size_t n, const std::uint64_t *seq)
{
    const std::size_t room = kStampsKept - std::min(kStampsKept, kept_stamps_.size());
    kept_stamps_.insert(kept_stamps_.end(), t_ns, t_ns + std::min(n, room));
#if GYRF_HAVE_BAGS
    if (seq && imu_ && imu_->has_seq())
        kept_seq_.insert(kept_seq_.end(), seq, seq + std::min(n, room));
#else
    (void)seq;
#endif
}

const StampGrid &Source::stamp_grid() const
{
    if (kept_stamps_.size() < 2)
        fail(ErrorKind::not_enough_data, "fewer than two time stamps read so far");
    if (grid_stamps_ != kept_stamps_.size()) {
        std::size_t row = 0;
        const bool counted = kept_seq_.size() == kept_stamps_.size();
        grid_ = fit_stamp_grid_ns(kept_stamps_.data(), counted ? kept_seq_.data() : nullptr, kept_stamps_.size(), &row);
        grid_stamps_ = kept_stamps_.size();
    }
    return grid_;
}

// A bag's stamp grid for its gap counters; null for devices, before two
// stamps, with stamps that go back, or where no grid fits (a rate change):
// then the step counts (count_gaps) stand.
const StampGrid *Source::bag_grid() const
{
#if GYRF_HAVE_BAGS
    if (imu_ && kept_stamps_.size() >= 2 && out_of_order() == 0) {
        try {
            return &stamp_grid();
        } catch (const Error &) {
        }
    }
#endif
    return nullptr;
}

std::uint64_t Source::gaps() const
{
    if (iio_)
        return iio_->gaps();
    const StampGrid *g = bag_grid();
    return g ? g->gaps : gaps_;
}

std::string Source::notes() const
{
    std::string out;
    if (imu_)
        for (const std::string &n : imu_->notes())
            out += (out.empty() ? "" : "\n") + n;
    return out;
}

std::uint64_t Source::lost_samples() const
{
    if (iio_)
        return iio_->lost_samples();
    const StampGrid *g = bag_grid();
    return g ? g->missing : lost_;
}

std::uint64_t Source::out_of_order() const
{
#if GYRF_HAVE_BAGS
    if (imu_)
        return imu_->counters().out_of_order;
#endif
    return 0;
}

std::uint64_t Source::duplicates() const
{
#if GYRF_HAVE_BAGS
    if (imu_)
        return imu_->counters().duplicates;
#endif
    return 0;
}

// Step counts (a step of more than 1.5 periods, the rate from the bag's
// count and span): the fallback of gaps() where no stamp grid fits.
void Source::count_gaps(const std::int64_t *t_ns, std::size_t n)
{
    for (std::size_t i = 0; i < n; ++i) {
        if (handed_ > 0 && rate_ > 0.0) {
            const double steps = ns_difference(t_ns[i], last_bag_stamp_) * 1e-9 * rate_;
            if (steps > 1.5) {
                ++gaps_;
                lost_ += static_cast<std::uint64_t>(std::llround(std::min(steps, 1e18))) - 1;
            }
        }
        if (handed_ == 0)
            first_stamp_ = t_ns[i];
        last_bag_stamp_ = t_ns[i];
        ++handed_;
    }
}

std::size_t Source::read_bag(std::int64_t *t_ns, double *values, std::size_t capacity, int timeout_ms)
{
#if GYRF_HAVE_BAGS
    if (ended_ || capacity == 0)
        return 0;
    if (realtime_ && handed_ > 0) {
        // Hand out what is due by now (stamps relative to the first, against
        // the wall clock since the first read); wait up to timeout_ms for the next.
        if (bag_t_.empty()) {
            bag_t_.resize(1);
            bag_gyro_.resize(3);
            bag_accel_.resize(3);
            bag_seq_.resize(1);
            if (imu_->read(bag_t_.data(), bag_gyro_.data(), bag_accel_.data(), 1, bag_seq_.data()) == 0) {
                ended_ = true;
                return 0;
            }
        }
        const auto due = opened_ + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                        std::clamp(ns_difference(bag_t_[0], first_stamp_), -9e18, 9e18)));
        const auto now = std::chrono::steady_clock::now();
        if (due > now) {
            const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(due - now);
            if (timeout_ms >= 0 && wait.count() > timeout_ms) {
                std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
                return 0;
            }
            std::this_thread::sleep_until(due);
        }
        t_ns[0] = bag_t_[0];
        for (std::size_t a = 0; a < axes_; ++a)
            values[a] = a < 3 ? bag_gyro_[a] : bag_accel_[a - 3];
        bag_t_.clear();
        count_gaps(t_ns, 1);
        keep_stamps(t_ns, 1, bag_seq_.data());
        return 1;
    }
    const std::size_t block = realtime_ ? 1 : capacity;
    bag_gyro_.resize(3 * block);
    bag_accel_.resize(3 * block);
    bag_seq_.resize(block);
    const std::size_t n = imu_->read(t_ns, bag_gyro_.data(), bag_accel_.data(), block, bag_seq_.data());
    if (n == 0) {
        ended_ = true;
        return 0;
    }
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t a = 0; a < axes_; ++a)
            values[i * axes_ + a] = a < 3 ? bag_gyro_[3 * i + a] : bag_accel_[3 * i + a - 3];
    if (rate_ == 0.0 && n > 1 && t_ns[n - 1] > t_ns[0])
        rate_ = static_cast<double>(n - 1) * 1e9 / ns_difference(t_ns[n - 1], t_ns[0]);
    if (realtime_)
        opened_ = std::chrono::steady_clock::now(); // the clock starts at the first sample
    count_gaps(t_ns, n);
    keep_stamps(t_ns, n, bag_seq_.data());
    return n;
#else
    (void)t_ns, (void)values, (void)capacity, (void)timeout_ms;
    return 0;
#endif
}

// One stamp per sample of a serial read of n samples that arrived at
// `arrival` s. A serial sensor samples on an even grid but its samples reach
// the host late by a latency that varies (bursts of a USB link, a host busy
// elsewhere); the smallest latency seen is the best clue to the grid. So the
// stamps lie on a line of slope one period (the configured rate=, else the
// rate measured from the arrivals so far) through the lowest arrival seen,
// its "floor": a read that comes late is stamped where its samples were
// taken, not where they arrived. The floor is lowered by every read that
// comes earlier than it, and raised where it would put a read's first sample
// before the previous read by more than the largest read so far (a sample
// not there at the previous read was taken after it, less one burst): there
// the sensor paused, and the hole stays in the stamps. With no period yet
// (the first read), or where the line would reach back to the previous
// read's stamps, the read is spread evenly up to the last stamp the line
// allows. Stamps always increase and never pass the arrival.
void Source::stamp_serial(double arrival, std::size_t n)
{
    if (n == 0)
        return;
    arrival = std::max(arrival, last_stamp_ + 1e-9 * static_cast<double>(n));
    const double k_first = static_cast<double>(stamped_), k_last = static_cast<double>(stamped_ + n - 1);
    double period = rate_ > 0.0 ? 1.0 / rate_ : 0.0;
    if (period == 0.0 && first_arrival_ >= 0.0 && k_last > first_k_last_ && arrival > first_arrival_)
        period = (arrival - first_arrival_) / (k_last - first_k_last_);
    double end = arrival; // the last sample's stamp
    if (period > 0.0) {
        double floor = first_arrival_ < 0.0 ? arrival - period * k_last : floor_at_ - period * floor_k_;
        if (first_arrival_ >= 0.0)
            floor = std::max(floor, prev_arrival_ - period * (k_first + static_cast<double>(largest_read_)));
        floor = std::min(floor, arrival - period * k_last);
        floor_k_ = k_last;
        floor_at_ = floor + period * k_last;
        end = floor_at_;
    }
    const double step = period > 0.0 ? period : 0.0;
    const double begin = end - step * static_cast<double>(n - 1);
    const bool spread = !(period > 0.0) || begin <= last_stamp_;
    for (std::size_t i = 0; i < n; ++i)
        pending_t_.push_back(spread ? last_stamp_ + (end - last_stamp_) * static_cast<double>(i + 1) / static_cast<double>(n)
                                    : begin + step * static_cast<double>(i));
    last_stamp_ = pending_t_.back();
    if (first_arrival_ < 0.0) {
        first_arrival_ = arrival;
        first_k_last_ = k_last;
        if (period == 0.0) { // the floor starts at the first read's arrival
            floor_k_ = k_last;
            floor_at_ = arrival;
        }
    }
    prev_arrival_ = arrival;
    largest_read_ = std::max<std::uint64_t>(largest_read_, n);
    stamped_ += n;
}

std::size_t Source::read(std::int64_t *t_ns, double *values, std::size_t capacity, int timeout_ms)
{
#if GYRF_HAVE_BAGS
    if (imu_)
        return read_bag(t_ns, values, capacity, timeout_ms);
#endif
    if (pending_t_.empty()) {
        if (iio_) {
            t_buf_.clear();
            v_buf_.clear();
            iio_->read(t_buf_, v_buf_, timeout_ms);
            pending_t_.insert(pending_t_.end(), t_buf_.begin(), t_buf_.end());
            pending_v_.insert(pending_v_.end(), v_buf_.begin(), v_buf_.end());
        } else {
            std::uint8_t buf[4096];
            const std::size_t n = port_->read(buf, sizeof buf, timeout_ms);
            const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
            samples_.clear();
            decoder_->feed(buf, n, samples_);
            stamp_serial(t, samples_.size());
            for (const auto &smp : samples_) {
                pending_v_.insert(pending_v_.end(), smp.rate.begin(), smp.rate.end());
                if (axes_ == 6)
                    pending_v_.insert(pending_v_.end(), smp.accel.begin(), smp.accel.end());
            }
        }
    }
    std::size_t count = 0;
    while (count < capacity && !pending_t_.empty()) {
        t_ns[count] = std::llround(pending_t_.front() * 1e9);
        pending_t_.pop_front();
        for (std::size_t a = 0; a < axes_; ++a) {
            values[count * axes_ + a] = pending_v_.front();
            pending_v_.pop_front();
        }
        ++count;
    }
    keep_stamps(t_ns, count);
    return count;
}

} // namespace gyrf::core
