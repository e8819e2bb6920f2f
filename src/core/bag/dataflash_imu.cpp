#include "bag/dataflash_imu.hpp"

#include "util/error.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace gyrf::core::bag {

namespace {

using Kind = DataflashImuKind;

// The columns a kind reads, all present, or false (a layout this reader does
// not know: the message is not offered as a topic).
struct Columns {
    const DataflashField *t = nullptr, *instance = nullptr;
    const DataflashField *g[3] = {}, *a[3] = {};
};

bool columns_of(const DataflashFormat &f, Kind k, Columns &c)
{
    auto vec = [&](const char *prefix, const DataflashField **dst) {
        static const char *const kAxis[] = {"X", "Y", "Z"};
        for (int i = 0; i < 3; ++i)
            dst[i] = f.field(std::string(prefix) + kAxis[i]);
        return dst[0] && dst[1] && dst[2];
    };
    c.instance = f.field("I");
    switch (k) {
    case Kind::imu: c.t = f.field("TimeUS"); return c.t && vec("Gyr", c.g) && vec("Acc", c.a);
    case Kind::gyr: c.t = f.field("SampleUS"); return c.t && vec("Gyr", c.g);
    case Kind::acc: c.t = f.field("SampleUS"); return c.t && vec("Acc", c.a);
    default: return false;
    }
}

constexpr double kMaxUs = 9.2e15; // what an int64 ns stamp holds (us_to_ns)

// "IMU" -> (imu, -1: instance by column); "IMU2" -> (imu, 1); "GYR1" -> (gyr, 0).
bool kind_of(const std::string &name, Kind &k, int &instance)
{
    const struct {
        const char *base;
        Kind kind;
    } kNames[] = {{"IMU", Kind::imu}, {"GYR", Kind::gyr}, {"ACC", Kind::acc}};
    for (const auto &n : kNames) {
        const std::string base = n.base;
        if (name == base) {
            k = n.kind;
            instance = -1;
            return true;
        }
        // IMU2, IMU3 (IMU is the first); GYR1..GYR3, ACC1..ACC3: the digit counts from 1.
        if (name.size() == base.size() + 1 && name.compare(0, base.size(), base) == 0 && name.back() >= '1' &&
            name.back() <= '3') {
            k = n.kind;
            instance = name.back() - '1';
            return true;
        }
    }
    return false;
}

const char *base_name(Kind k)
{
    switch (k) {
    case Kind::imu: return "IMU";
    case Kind::gyr: return "GYR";
    case Kind::acc: return "ACC";
    case Kind::pair: return "GYR+ACC";
    case Kind::isb_gyro: return "ISB_GYR";
    case Kind::isb_accel: return "ISB_ACC";
    }
    return "";
}

std::string topic_name(Kind k, int instance)
{
    return instance == 0 ? base_name(k) : std::string(base_name(k)) + "/" + std::to_string(instance);
}

// INS_GYR_ID, INS_GYR2_ID, ... for the instance's gyro; INS_ACC_ID ... for its accelerometer.
std::uint32_t device_id(const DataflashLog &log, bool gyro, int instance)
{
    const std::string name =
        std::string("INS_") + (gyro ? "GYR" : "ACC") + (instance == 0 ? "" : std::to_string(instance + 1)) + "_ID";
    const auto it = log.parameters().find(name);
    // A value no 32-bit id can be is no device id: 0, as for none.
    return it == log.parameters().end() || !(it->second >= 0.0 && it->second <= 4294967295.0)
               ? 0u
               : static_cast<std::uint32_t>(it->second);
}

// A batch header (ISBH).
struct Batch {
    int sensor = 0, instance = 0; // type 0 accelerometer, 1 gyro
    double mul = 0.0, rate_hz = 0.0;
    std::uint64_t count = 0, sample_us = 0, offset = 0;
};

struct BatchColumns {
    const DataflashField *n = nullptr, *type = nullptr, *instance = nullptr, *mul = nullptr, *count = nullptr,
                         *sample_us = nullptr, *rate = nullptr;
    const DataflashField *dn = nullptr, *seq = nullptr, *x = nullptr, *y = nullptr, *z = nullptr;
    bool ok = false;
};

BatchColumns batch_columns(const DataflashLog &log)
{
    BatchColumns c;
    const DataflashFormat *h = log.find("ISBH"), *d = log.find("ISBD");
    if (!h || !d)
        return c;
    c.n = h->field("N"), c.type = h->field("type"), c.instance = h->field("instance"), c.mul = h->field("mul");
    c.count = h->field("smp_cnt"), c.sample_us = h->field("SampleUS"), c.rate = h->field("smp_rate");
    c.dn = d->field("N"), c.seq = d->field("seqno"), c.x = d->field("x"), c.y = d->field("y"), c.z = d->field("z");
    c.ok = c.n && c.type && c.instance && c.mul && c.count && c.sample_us && c.rate && c.dn && c.seq && c.x && c.y &&
           c.z && c.x->type == 'a' && c.y->type == 'a' && c.z->type == 'a';
    return c;
}

// The samples each ISBD block starts after the last: INS_LOG_BAT_LGCT
// (BatchSampler's samples_per_msg, 32 unless set); a block holds 32.
std::uint64_t block_step(const DataflashLog &log)
{
    const auto it = log.parameters().find("INS_LOG_BAT_LGCT");
    return it != log.parameters().end() && it->second >= 1.0 ? static_cast<std::uint64_t>(it->second) : 32u;
}

constexpr std::uint64_t kBlock = 32; // ISBD's int16_t[32] arrays

// Every batch header by its number N (the latest with that N: the sampler's
// numbers wrap at 65536 in a long log, and its blocks follow it).
void read_batches(const DataflashLog &log, const BatchColumns &c, std::vector<std::pair<std::uint64_t, Batch>> &out)
{
    const DataflashFormat *h = log.find("ISBH");
    for (std::uint64_t at : log.messages(*h)) {
        const std::uint8_t *p = log.data(at);
        Batch b;
        const std::string &file = log.name();
        b.sensor = static_cast<int>(whole_number(DataflashLog::value(*c.type, p), 255, "ISBH type", file, at - 3));
        b.instance = static_cast<int>(whole_number(DataflashLog::value(*c.instance, p), 255, "ISBH instance", file, at - 3));
        b.mul = DataflashLog::value(*c.mul, p);
        b.rate_hz = DataflashLog::value(*c.rate, p);
        b.count = whole_number(DataflashLog::value(*c.count, p), 1e9, "ISBH smp_cnt", file, at - 3);
        b.sample_us = whole_number(DataflashLog::value(*c.sample_us, p), kMaxUs, "ISBH SampleUS", file, at - 3);
        b.offset = at;
        out.push_back({at, b});
    }
}

} // namespace

std::vector<DataflashImuTopic> dataflash_imu_topics(const DataflashLog &log)
{
    std::vector<DataflashImuTopic> out;
    for (const auto &[type, f] : log.formats()) {
        Kind k;
        int named_instance;
        Columns c;
        if (!kind_of(f.name, k, named_instance) || !columns_of(f, k, c))
            continue;
        const std::vector<std::uint64_t> &msgs = log.messages(f);
        if (msgs.empty())
            continue;
        const bool by_column = named_instance < 0 && c.instance;
        std::map<int, DataflashImuTopic> found;
        for (std::uint64_t at : msgs) {
            const std::uint8_t *p = log.data(at);
            const int inst =
                by_column ? static_cast<int>(whole_number(DataflashLog::value(*c.instance, p), 255, "instance", log.name(), at - 3))
                          : std::max(named_instance, 0);
            DataflashImuTopic &t = found[inst];
            const auto us = static_cast<std::uint64_t>(us_to_ns(DataflashLog::value(*c.t, p), log.name(), at - 3) / 1000);
            if (t.samples == 0)
                t.first_us = us;
            t.last_us = us;
            ++t.samples;
        }
        for (auto &[inst, t] : found) {
            t.name = topic_name(k, inst);
            t.kind = k;
            t.instance = inst;
            t.format = &f;
            t.by_column = by_column;
            t.gyro = k != Kind::acc;
            t.accel = k != Kind::gyr;
            t.device_id = device_id(log, t.gyro, inst);
            if (t.samples > 1 && t.last_us > t.first_us)
                t.rate_hz = static_cast<double>(t.samples - 1) * 1e6 / static_cast<double>(t.last_us - t.first_us);
            out.push_back(t);
        }
    }
    // IMU first, then GYR, ACC; instances in order.
    std::stable_sort(out.begin(), out.end(), [](const DataflashImuTopic &a, const DataflashImuTopic &b) {
        return a.kind != b.kind ? a.kind < b.kind : a.instance < b.instance;
    });
    // Each IMU's GYR and ACC as one six-axis topic.
    const std::size_t singles = out.size();
    for (std::size_t g = 0; g < singles; ++g) {
        if (out[g].kind != Kind::gyr)
            continue;
        for (std::size_t a = 0; a < singles; ++a)
            if (out[a].kind == Kind::acc && out[a].instance == out[g].instance && out[a].samples == out[g].samples) {
                DataflashImuTopic t = out[g];
                t.kind = Kind::pair;
                t.name = topic_name(Kind::pair, t.instance);
                t.accel_format = out[a].format;
                t.accel = true;
                out.push_back(t);
            }
    }
    // The batch sampler's sensors.
    const BatchColumns c = batch_columns(log);
    if (c.ok) {
        std::vector<std::pair<std::uint64_t, Batch>> batches;
        read_batches(log, c, batches);
        std::map<std::pair<int, int>, double> found; // (sensor type, instance) -> smp_rate
        for (const auto &[at, b] : batches)
            if (b.sensor == 0 || b.sensor == 1)
                found[{b.sensor, b.instance}] = b.rate_hz;
        for (const auto &[key, rate] : found) {
            DataflashImuTopic t;
            t.kind = key.first == 1 ? Kind::isb_gyro : Kind::isb_accel;
            t.instance = key.second;
            t.name = topic_name(t.kind, t.instance);
            t.format = log.find("ISBD");
            t.gyro = t.kind == Kind::isb_gyro;
            t.accel = !t.gyro;
            t.device_id = device_id(log, t.gyro, t.instance);
            t.rate_hz = rate;
            // The samples its blocks hold (a batch cut short holds fewer than its header says).
            std::vector<std::int64_t> ns;
            std::vector<double> g, a;
            std::vector<std::string> notes;
            read_dataflash_imu(log, t, log.name(), ns, g, a, notes);
            if (ns.empty())
                continue;
            t.samples = ns.size();
            t.first_us = static_cast<std::uint64_t>(ns.front() / 1000);
            t.last_us = static_cast<std::uint64_t>(ns.back() / 1000);
            out.push_back(t);
        }
    }
    return out;
}

const DataflashImuTopic &find_dataflash_imu_topic(const std::vector<DataflashImuTopic> &topics,
                                                  const std::string &name, const std::string &file)
{
    for (const DataflashImuTopic &t : topics) {
        if (t.name == name || (t.instance == 0 && name == t.name + "/0"))
            return t;
        // The older names of an instance's messages: IMU2, GYR1, ACC3.
        if (t.format && !t.by_column && (t.kind == Kind::imu || t.kind == Kind::gyr || t.kind == Kind::acc) &&
            name == t.format->name)
            return t;
    }
    std::string list;
    for (const DataflashImuTopic &t : topics)
        list += "\n  " + t.name + "  " + std::to_string(t.samples) + " samples" +
                (t.gyro && t.accel ? ", gyro + accel" : t.gyro ? ", gyro" : ", accel");
    fail(ErrorKind::invalid_argument,
         file + ": no IMU topic \"" + name + "\"" + (list.empty() ? " (the log has none)" : "; its IMU topics:" + list));
}

void read_dataflash_imu(const DataflashLog &log, const DataflashImuTopic &topic, const std::string &file,
                        std::vector<std::int64_t> &t_ns, std::vector<double> &gyro, std::vector<double> &accel,
                        std::vector<std::string> &notes)
{
    t_ns.clear();
    gyro.clear();
    accel.clear();
    if (topic.kind == Kind::pair) {
        // The two halves apart, then paired: the gyro's stamps, the accelerometer's values.
        DataflashImuTopic g = topic, a = topic;
        g.kind = Kind::gyr;
        a.kind = Kind::acc;
        a.format = topic.accel_format;
        std::vector<std::int64_t> ta;
        std::vector<double> unused_g, unused_a;
        read_dataflash_imu(log, g, file, t_ns, gyro, unused_a, notes);
        read_dataflash_imu(log, a, file, ta, unused_g, accel, notes);
        if (ta.size() != t_ns.size())
            fail(ErrorKind::bad_data, file + ": " + topic.name + ": " + std::to_string(t_ns.size()) + " GYR and " +
                                          std::to_string(ta.size()) + " ACC samples");
        for (std::size_t i = 1; i < t_ns.size(); ++i) {
            const double half = 0.5 * static_cast<double>(t_ns[i] - t_ns[i - 1]);
            if (std::abs(static_cast<double>(ta[i] - t_ns[i])) > half)
                fail(ErrorKind::bad_data, file + ": " + topic.name + ": sample " + std::to_string(i) +
                                              ": the GYR and ACC samples part (SampleUS " +
                                              std::to_string(t_ns[i] / 1000) + " and " + std::to_string(ta[i] / 1000) +
                                              "): read them as " + topic_name(Kind::gyr, topic.instance) + " and " +
                                              topic_name(Kind::acc, topic.instance));
        }
        return;
    }
    t_ns.reserve(topic.samples);
    gyro.reserve(3 * topic.samples);
    accel.reserve(3 * topic.samples);
    if (topic.kind == Kind::isb_gyro || topic.kind == Kind::isb_accel) {
        const BatchColumns c = batch_columns(log);
        std::vector<std::pair<std::uint64_t, Batch>> batches;
        read_batches(log, c, batches);
        const int sensor = topic.kind == Kind::isb_gyro ? 1 : 0;
        const std::uint64_t step = block_step(log), per_block = std::min(step, kBlock);
        // The blocks in file order, each with the latest header of its number before it.
        std::map<std::uint64_t, const Batch *> open; // N -> header
        std::size_t next_header = 0;
        std::uint64_t orphans = 0, overflow = 0;
        for (std::uint64_t at : log.messages(*topic.format)) {
            while (next_header < batches.size() && batches[next_header].first < at) {
                const Batch &b = batches[next_header].second;
                const std::uint8_t *hp = log.data(b.offset);
                open[whole_number(DataflashLog::value(*c.n, hp), 1e15, "ISBH N", file, b.offset - 3)] = &b;
                ++next_header;
            }
            const std::uint8_t *p = log.data(at);
            const auto it = open.find(whole_number(DataflashLog::value(*c.dn, p), 1e15, "ISBD N", file, at - 3));
            if (it == open.end()) {
                ++orphans;
                continue;
            }
            const Batch &b = *it->second;
            if (b.sensor != sensor || b.instance != topic.instance)
                continue;
            if (!(b.mul > 0.0) || !(b.rate_hz > 0.0))
                fail_at(file, b.offset - 3, "ISBH: batch with mul " + std::to_string(b.mul) + " and smp_rate " +
                                                std::to_string(b.rate_hz) + " Hz: its samples cannot be scaled or stamped");
            const std::uint64_t seq = whole_number(DataflashLog::value(*c.seq, p), 1e9, "ISBD seqno", file, at - 3);
            for (std::uint64_t k = 0; k < per_block; ++k) {
                const std::uint64_t i = seq * step + k;
                if (i >= b.count) {
                    ++overflow;
                    break;
                }
                const double us = static_cast<double>(b.sample_us) + static_cast<double>(i) * 1e6 / b.rate_hz;
                us_to_ns(us, file, at - 3); // in range, then to the ns
                t_ns.push_back(static_cast<std::int64_t>(std::llround(us * 1e3)));
                const double v[3] = {DataflashLog::array_value(*c.x, p, k) / b.mul,
                                     DataflashLog::array_value(*c.y, p, k) / b.mul,
                                     DataflashLog::array_value(*c.z, p, k) / b.mul};
                for (int a = 0; a < 3; ++a) {
                    gyro.push_back(sensor == 1 ? v[a] : 0.0);
                    accel.push_back(sensor == 0 ? v[a] : 0.0);
                }
            }
        }
        if (orphans)
            notes.push_back(file + ": " + std::to_string(orphans) +
                            " ISBD blocks without an ISBH before them (their batch's header was not logged) skipped");
        if (overflow)
            notes.push_back(file + ": " + topic.name + ": " + std::to_string(overflow) +
                            " ISBD blocks reach past their batch's smp_cnt: the samples past it skipped");
        return;
    }
    Columns c;
    columns_of(*topic.format, topic.kind, c);
    for (std::uint64_t at : log.messages(*topic.format)) {
        const std::uint8_t *p = log.data(at);
        if (topic.by_column && static_cast<int>(whole_number(DataflashLog::value(*c.instance, p), 255, "instance", file, at - 3)) !=
                                   topic.instance)
            continue;
        t_ns.push_back(us_to_ns(DataflashLog::value(*c.t, p), file, at - 3));
        for (int a = 0; a < 3; ++a) {
            gyro.push_back(c.g[a] ? DataflashLog::value(*c.g[a], p) : 0.0);
            accel.push_back(c.a[a] ? DataflashLog::value(*c.a[a], p) : 0.0);
        }
    }
}

} // namespace gyrf::core::bag
