#include "bag/ulog_imu.hpp"

#include "util/error.hpp"

#include <algorithm>
#include <cmath>

namespace gyrf::core::bag {

namespace {

enum class Kind { combined, gyro, accel, vehicle_imu, gyro_fifo, accel_fifo, none };

Kind kind_of(const std::string &name)
{
    return name == "sensor_combined"     ? Kind::combined
           : name == "sensor_gyro"       ? Kind::gyro
           : name == "sensor_accel"      ? Kind::accel
           : name == "vehicle_imu"       ? Kind::vehicle_imu
           : name == "sensor_gyro_fifo"  ? Kind::gyro_fifo
           : name == "sensor_accel_fifo" ? Kind::accel_fifo
                                         : Kind::none;
}

// The fields a kind needs, all present, or false (a format of another PX4
// version that this reader does not know: the topic is not offered).
struct Fields {
    const UlogField *t = nullptr;          // the sample time
    const UlogField *g[3] = {}, *a[3] = {}; // gyro, accel (or the delta angle / velocity)
    const UlogField *g_dt = nullptr, *a_dt = nullptr; // vehicle_imu's integration times (us)
    const UlogField *accel_rel = nullptr;  // sensor_combined's accelerometer_timestamp_relative
    const UlogField *dt = nullptr, *scale = nullptr, *count = nullptr; // FIFO
    const UlogField *device = nullptr;
    std::size_t fifo_capacity = 0;
};

bool fields_of(const UlogFormat &f, Kind k, Fields &out)
{
    auto get = [&](const std::string &n) { return f.field(n); };
    auto vec = [&](const std::string &base, const UlogField **dst, bool indexed) {
        static const char *const kAxis[] = {"x", "y", "z"};
        for (int i = 0; i < 3; ++i)
            dst[i] = get(indexed ? base + "[" + std::to_string(i) + "]" : std::string(kAxis[i]));
        return dst[0] && dst[1] && dst[2];
    };
    switch (k) {
    case Kind::combined:
        out.t = get("timestamp");
        out.accel_rel = get("accelerometer_timestamp_relative");
        return out.t && vec("gyro_rad", out.g, true) && vec("accelerometer_m_s2", out.a, true);
    case Kind::gyro:
    case Kind::accel:
        out.t = get("timestamp_sample") ? get("timestamp_sample") : get("timestamp");
        out.device = get("device_id");
        return out.t && vec("", k == Kind::gyro ? out.g : out.a, false);
    case Kind::vehicle_imu:
        out.t = get("timestamp_sample");
        out.g_dt = get("delta_angle_dt");
        out.a_dt = get("delta_velocity_dt");
        out.device = get("gyro_device_id");
        return out.t && out.g_dt && out.a_dt && vec("delta_angle", out.g, true) && vec("delta_velocity", out.a, true);
    case Kind::gyro_fifo:
    case Kind::accel_fifo: {
        out.t = get("timestamp_sample");
        out.dt = get("dt");
        out.scale = get("scale");
        out.count = get("samples");
        out.device = get("device_id");
        const UlogField **dst = k == Kind::gyro_fifo ? out.g : out.a;
        for (int i = 0; i < 3; ++i) // each axis's array, by its first element
            dst[i] = get(std::string(i == 0 ? "x" : i == 1 ? "y" : "z") + "[0]");
        if (!(out.t && out.dt && out.scale && out.count && dst[0] && dst[1] && dst[2]))
            return false;
        // The arrays' length: x[0] .. x[n-1] present.
        while (get("x[" + std::to_string(out.fifo_capacity) + "]"))
            ++out.fifo_capacity;
        return out.fifo_capacity > 0;
    }
    default: return false;
    }
}


} // namespace

std::vector<UlogImuTopic> ulog_imu_topics(const UlogLog &log)
{
    std::vector<UlogImuTopic> out;
    for (const UlogSubscription &s : log.subscriptions()) {
        const Kind k = kind_of(s.name);
        Fields f;
        if (k == Kind::none || s.messages == 0 || !fields_of(*s.format, k, f))
            continue;
        UlogImuTopic t;
        t.name = s.multi_id == 0 ? s.name : s.name + "/" + std::to_string(s.multi_id);
        t.subscription = &s;
        t.gyro = k != Kind::accel && k != Kind::accel_fifo;
        t.accel = k == Kind::combined || k == Kind::accel || k == Kind::vehicle_imu || k == Kind::accel_fifo;
        t.fifo = k == Kind::gyro_fifo || k == Kind::accel_fifo;
        const std::vector<UlogMessage> &m = log.messages(s);
        const std::uint8_t *first = log.data(m.front()), *last = log.data(m.back());
        if (f.device)
            if (const double id = UlogLog::value(*f.device, first); id >= 0.0 && id <= 4294967295.0)
                t.device_id = static_cast<std::uint32_t>(id); // else no 32-bit id: none, 0
        // (us_to_ns: stamps a ns clock holds, or the log is refused at the message.)
        t.first_us = static_cast<std::uint64_t>(us_to_ns(UlogLog::value(*f.t, first), log.name(), m.front().offset) / 1000);
        t.last_us = static_cast<std::uint64_t>(us_to_ns(UlogLog::value(*f.t, last), log.name(), m.back().offset) / 1000);
        if (t.fifo) {
            for (const UlogMessage &msg : m)
                t.samples += whole_number(UlogLog::value(*f.count, log.data(msg)), 65535, "FIFO samples", log.name(),
                                          msg.offset);
            const double n0 = UlogLog::value(*f.count, first), dt0 = UlogLog::value(*f.dt, first);
            // The block's first sample; 0 where its dt would put it before boot
            // (or is no number: read_ulog_imu refuses such a block).
            const double f0 = static_cast<double>(t.first_us) - (n0 - 1) * dt0;
            if (!(f0 >= 0.0))
                t.first_us = 0;
            else if (f0 < static_cast<double>(t.first_us))
                t.first_us = static_cast<std::uint64_t>(f0);
        } else {
            t.samples = s.messages;
        }
        if (t.samples > 1 && t.last_us > t.first_us)
            t.rate_hz = static_cast<double>(t.samples - 1) * 1e6 / static_cast<double>(t.last_us - t.first_us);
        out.push_back(t);
    }
    // Each instance's gyro and accelerometer FIFOs as one six-axis topic.
    const std::size_t singles = out.size();
    for (std::size_t g = 0; g < singles; ++g) {
        if (out[g].subscription->name != "sensor_gyro_fifo")
            continue;
        for (std::size_t a = 0; a < singles; ++a)
            if (out[a].subscription->name == "sensor_accel_fifo" &&
                out[a].subscription->multi_id == out[g].subscription->multi_id && out[a].samples == out[g].samples) {
                UlogImuTopic t = out[g];
                const std::uint8_t m = t.subscription->multi_id;
                t.name = m == 0 ? "sensor_imu_fifo" : "sensor_imu_fifo/" + std::to_string(m);
                t.accel_subscription = out[a].subscription;
                t.accel = true;
                out.push_back(t);
            }
    }
    return out;
}

const UlogImuTopic &find_ulog_imu_topic(const std::vector<UlogImuTopic> &topics, const std::string &name,
                                        const std::string &file)
{
    for (const UlogImuTopic &t : topics)
        if (t.name == name || (t.subscription->multi_id == 0 && name == t.name + "/0"))
            return t;
    std::string list;
    for (const UlogImuTopic &t : topics)
        list += "\n  " + t.name + "  " + std::to_string(t.samples) + " samples" +
                (t.gyro && t.accel ? ", gyro + accel" : t.gyro ? ", gyro" : ", accel");
    fail(ErrorKind::invalid_argument,
         file + ": no IMU topic \"" + name + "\"" + (list.empty() ? " (the log has none)" : "; its IMU topics:" + list));
}

void read_ulog_imu(const UlogLog &log, const UlogImuTopic &topic, const std::string &file,
                   std::vector<std::int64_t> &t_ns, std::vector<double> &gyro, std::vector<double> &accel)
{
    if (topic.accel_subscription) {
        // The two FIFOs apart, then paired: the gyro's stamps, the accelerometer's values.
        UlogImuTopic g = topic, a = topic;
        g.accel_subscription = a.accel_subscription = nullptr;
        a.subscription = topic.accel_subscription;
        std::vector<std::int64_t> ta;
        std::vector<double> unused_g, unused_a;
        read_ulog_imu(log, g, file, t_ns, gyro, unused_a);
        read_ulog_imu(log, a, file, ta, unused_g, accel);
        if (ta.size() != t_ns.size())
            fail(ErrorKind::bad_data, file + ": " + topic.name + ": " + std::to_string(t_ns.size()) + " gyro and " +
                                          std::to_string(ta.size()) + " accelerometer FIFO samples");
        for (std::size_t i = 1; i < t_ns.size(); ++i) {
            const double half = 0.5 * static_cast<double>(t_ns[i] - t_ns[i - 1]);
            if (std::abs(static_cast<double>(ta[i] - t_ns[i])) > half)
                fail(ErrorKind::bad_data, file + ": " + topic.name + ": sample " + std::to_string(i) +
                                              ": the gyro and accelerometer FIFOs part (stamps " +
                                              std::to_string(t_ns[i]) + " and " + std::to_string(ta[i]) +
                                              " ns): read them as sensor_gyro_fifo and sensor_accel_fifo");
        }
        return;
    }
    const UlogSubscription &s = *topic.subscription;
    const Kind k = kind_of(s.name);
    Fields f;
    fields_of(*s.format, k, f);
    const std::vector<UlogMessage> &msgs = log.messages(s);
    t_ns.clear();
    gyro.clear();
    accel.clear();
    t_ns.reserve(topic.samples);
    gyro.reserve(3 * topic.samples);
    accel.reserve(3 * topic.samples);
    for (const UlogMessage &m : msgs) {
        const std::uint8_t *p = log.data(m);
        const double t = UlogLog::value(*f.t, p);
        if (topic.fifo) {
            const auto n = static_cast<std::size_t>(whole_number(UlogLog::value(*f.count, p), 65535, "FIFO samples", file, m.offset));
            const double dt = UlogLog::value(*f.dt, p), scale = UlogLog::value(*f.scale, p);
            if (n > f.fifo_capacity)
                fail_at(file, m.offset, s.name + ": " + std::to_string(n) + " samples in arrays of " +
                                            std::to_string(f.fifo_capacity));
            if (!(dt > 0.0) && n > 1)
                fail_at(file, m.offset, s.name + ": dt " + std::to_string(dt) + " us between samples");
            const UlogField *const *axes = k == Kind::gyro_fifo ? f.g : f.a;
            for (std::size_t i = 0; i < n; ++i) {
                // Sample i of n: the block's stamp is its newest sample's.
                const double us = t - static_cast<double>(n - 1 - i) * dt;
                us_to_ns(us, file, m.offset); // in range, then to the ns
                t_ns.push_back(static_cast<std::int64_t>(std::llround(us * 1e3)));
                double v[3];
                for (int a = 0; a < 3; ++a) // element i of the axis's array (the reader's checks bound n)
                    v[a] = UlogLog::value_at(*axes[a], p, i) * scale;
                for (int a = 0; a < 3; ++a) {
                    gyro.push_back(k == Kind::gyro_fifo ? v[a] : 0.0);
                    accel.push_back(k == Kind::accel_fifo ? v[a] : 0.0);
                }
            }
            continue;
        }
        t_ns.push_back(us_to_ns(t, file, m.offset));
        double gdiv = 1.0, adiv = 1.0;
        if (k == Kind::vehicle_imu) {
            gdiv = UlogLog::value(*f.g_dt, p) * 1e-6;
            adiv = UlogLog::value(*f.a_dt, p) * 1e-6;
            if (!(gdiv > 0.0) || !(adiv > 0.0))
                fail_at(file, m.offset, s.name + ": an integration time of 0 us (delta_angle_dt " +
                                            std::to_string(gdiv * 1e6) + ", delta_velocity_dt " +
                                            std::to_string(adiv * 1e6) + ")");
        }
        for (int a = 0; a < 3; ++a) {
            gyro.push_back(f.g[a] ? UlogLog::value(*f.g[a], p) / gdiv : 0.0);
            accel.push_back(f.a[a] ? UlogLog::value(*f.a[a], p) / adiv : 0.0);
        }
    }
}

} // namespace gyrf::core::bag
