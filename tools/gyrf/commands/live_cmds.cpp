// `gyrf devices`, `gyrf record`, `gyrf live`, `gyrf monitor`: live gyros
// through the C API's gyrf_source_* (IIO, serial, bags and flight logs), or a
// recording replayed at its own rate.
#include "commands.hpp"

#include "bag_input.hpp"

#include "choices.hpp"
#include "common.hpp"
#include "handles.hpp"
#include "input.hpp"
#include "sim.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace gyrf_tool {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

// Seconds from "2h", "30m", "90s", "1.5" (s); `option` names it in the error.
double parse_duration(const std::string &text, const char *option = "--duration")
{
    char *end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    const std::string unit = end ? end : "";
    const double f = unit.empty() || unit == "s" ? 1.0 : unit == "m" || unit == "min" ? 60.0 : unit == "h" ? 3600.0 : -1.0;
    if (end == text.c_str() || !(v > 0.0) || f < 0.0)
        throw CommandError{2, std::string(option) + " " + text + ": a positive time such as 2h, 30m, 90s or 1.5"};
    if (!std::isfinite(v * f) || v * f > 1e9)
        throw CommandError{2, std::string(option) + " " + text + ": longer than 1e9 s"};
    return v * f;
}

// How a recording is replayed: the options every file-reading command takes.
struct ReplayOptions {
    std::string column, time_column, scale = "1";
    double rate = 0.0; // Hz; 0: the file's Fs preamble, else its time stamps
    std::string no_data_timeout = "10s"; // live sources: silence that ends the command
};

// A sample source: a live one through the C API, or a file replayed.
class Source {
public:
    Source(const std::string &spec, bool realtime, const ReplayOptions &ro) : spec_(spec), realtime_(realtime)
    {
        const bool bag = spec.rfind("bag:", 0) == 0;
        if (spec.rfind("iio:", 0) == 0 || spec.rfind("serial:", 0) == 0 || bag) {
            no_data_s_ = parse_duration(ro.no_data_timeout, "--no-data-timeout");
            // A bag replays at its own rate unless --fast (or the URI's pace=) says otherwise.
            std::string uri = spec;
            if (bag && realtime && spec.find("pace=") == std::string::npos)
                uri += (spec.find('?') == std::string::npos ? "?" : "&") + std::string("pace=realtime");
            live_ = std::make_unique<SourceHandle>(uri);
            size_t axes = 0;
            const char *unit = nullptr;
            gyrf_source_info(live_->h, &axes, &rate_, &unit);
            axes_ = axes;
            unit_ = unit;
            const char *xyz[3] = {"x", "y", "z"};
            for (std::size_t a = 0; a < axes_; ++a) {
                const char *name = nullptr;
                if (bag && gyrf_source_channel(live_->h, a, &name, nullptr) == GYRF_OK && name)
                    names_.push_back(name);
                else
                    names_.push_back(axes_ == 1 ? "rate" : xyz[a % 3]);
            }
            return;
        }
        // A recording. A gyrf recording (header t, then one column per axis)
        // replays whole, its stamps included, unless --column says otherwise;
        // any other file as every command reads it (first numeric column).
        std::string columns = ro.column, time_column = ro.time_column;
        if (columns.empty() && spec != "-") {
            const std::vector<std::string> header = read_header(spec);
            if (header.size() >= 2 && header.front() == "t") {
                if (time_column.empty())
                    time_column = "t";
                for (std::size_t i = 1; i < header.size(); ++i)
                    columns += (i > 1 ? "," : "") + header[i];
            }
        }
        rec_ = std::make_unique<Recording>(read_recording(spec, columns, time_column, parse_scale(ro.scale)));
        report_gaps(*rec_, true);
        if (ro.rate > 0)
            rate_ = ro.rate;
        else if (rec_->rate_hz && *rec_->rate_hz > 0)
            rate_ = *rec_->rate_hz;
        else if (rec_->time_rate_hz)
            rate_ = *rec_->time_rate_hz;
        else
            throw CommandError{2, spec + ": a replayed file needs a rate: --rate, an Fs preamble (as gyrf record "
                                         "writes) or --time-column"};
        axes_ = rec_->axes.size();
        for (const auto &a : rec_->axes)
            names_.push_back(a.column);
        unit_ = "input unit";
        if (const auto it = rec_->preamble.find("unit"); it != rec_->preamble.end())
            unit_ = it->second;
    }
    Source(const Source &) = delete;
    Source &operator=(const Source &) = delete;
    std::size_t axes() const { return axes_; }
    const std::vector<std::string> &names() const { return names_; } // one per axis
    double rate() const { return rate_; }
    const std::string &unit() const { return unit_; }
    bool replay() const { return rec_ != nullptr; }

    // Next block (a live source: what arrives within wait_ms, maybe nothing);
    // false at the end of a replayed file. A live source silent for longer
    // than --no-data-timeout is an error.
    bool read(std::vector<double> &t, std::vector<double> &v, int wait_ms = 200)
    {
        t.clear();
        v.clear();
        if (live_) {
            t.resize(256);
            v.resize(256 * axes_);
            size_t n = 0;
            const gyrf_status st = gyrf_source_read(live_->h, t.data(), v.data(), 256, &n, std::max(0, wait_ms));
            if (st != GYRF_OK)
                throw CommandError{1, spec_ + ": " + gyrf_source_last_error(live_->h)};
            t.resize(n);
            v.resize(n * axes_);
            int ended = 0;
            if (n == 0 && gyrf_source_ended(live_->h, &ended) == GYRF_OK && ended)
                return false; // a bag's last sample is out
            const auto now = std::chrono::steady_clock::now();
            if (n > 0)
                last_data_ = now;
            else if (std::chrono::duration<double>(now - last_data_).count() > no_data_s_)
                throw CommandError{1, spec_ + ": no data for " + shortest(no_data_s_) +
                                          " s (is the device streaming? --no-data-timeout sets the limit)"};
            return true;
        }
        const std::size_t count = rec_->axes.front().values.size();
        if (pos_ >= count)
            return false;
        const std::size_t block = std::max<std::size_t>(1, static_cast<std::size_t>(rate_ / 20.0)); // 50 ms
        const std::size_t end = std::min(count, pos_ + block);
        for (; pos_ < end; ++pos_) {
            t.push_back(rec_->time_s.empty() ? static_cast<double>(pos_) / rate_ : rec_->time_s[pos_]);
            for (const auto &axis : rec_->axes)
                v.push_back(axis.values[pos_]);
        }
        if (realtime_)
            std::this_thread::sleep_until(start_ + std::chrono::duration<double>(static_cast<double>(pos_) / rate_));
        return true;
    }

private:
    std::string spec_;
    bool realtime_;
    std::unique_ptr<SourceHandle> live_;
    std::unique_ptr<Recording> rec_;
    std::vector<std::string> names_;
    std::size_t axes_ = 0, pos_ = 0;
    double rate_ = 0.0;
    std::string unit_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point last_data_ = start_;
    double no_data_s_ = 10.0;
};

// ---------------------------------------------------------------- devices
struct DevicesOptions {
    std::string sysfs = "/sys/bus/iio/devices";
    bool sysfs_given = false;
    bool json = false;
};

int run_devices(const DevicesOptions &o)
{
    // No IIO subsystem in this kernel: no gyro, said as such; a folder the
    // user named that is not there is an error.
    if (!o.sysfs_given && ::access(o.sysfs.c_str(), F_OK) != 0) {
        if (o.json)
            std::cout << "[]\n";
        else
            std::printf("no IIO gyro (%s does not exist: no IIO driver is loaded)\n", o.sysfs.c_str());
        return 0;
    }
    size_t n = 0;
    if (const gyrf_status st = gyrf_iio_list(o.sysfs.c_str(), nullptr, 0, &n); st != GYRF_OK)
        throw CommandError{2, std::string("cannot list IIO devices: ") + status_message(st, gyrf_source_open_error())};
    std::vector<gyrf_iio_info> info(n);
    for (auto &i : info)
        i.struct_size = sizeof i;
    gyrf_iio_list(o.sysfs.c_str(), info.data(), n, &n);
    // The source to open each by: its name, unless the name was cut (too long
    // to open by) or another device has the same one; then its number.
    auto source_of = [&](const gyrf_iio_info &i) {
        const std::string name = i.name;
        const bool cut = name.size() >= 3 && name.compare(name.size() - 3, 3, "...") == 0 && name.size() >= 63;
        std::size_t same = 0;
        for (const auto &other : info)
            same += name == other.name;
        const std::string id = i.id;
        return cut || same > 1 ? "iio:" + id.substr(id.find_first_of("0123456789")) : "iio:" + name;
    };
    if (o.json) {
        nlohmann::json j = nlohmann::json::array();
        for (const auto &i : info) {
            std::vector<std::string> axes;
            for (int a = 0; a < 3; ++a)
                if (i.axes & (1u << a))
                    axes.push_back(std::string(1, "xyz"[a]));
            j.push_back({{"id", i.id}, {"name", i.name}, {"axes", axes}, {"rate_hz", i.rate_hz},
                         {"available", i.available}, {"source", source_of(i)}});
        }
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    if (info.empty()) {
        std::printf("no IIO gyro under %s\n", o.sysfs.c_str());
        return 0;
    }
    std::printf("%-14s %-16s %-6s %10s  %-16s %s\n", "id", "name", "axes", "rate [Hz]", "source", "available rates");
    for (const auto &i : info) {
        std::string axes;
        for (int a = 0; a < 3; ++a)
            if (i.axes & (1u << a))
                axes += "xyz"[a];
        std::printf("%-14s %-16s %-6s %10g  %-16s %s\n", i.id, i.name, axes.c_str(), i.rate_hz, source_of(i).c_str(),
                    i.available);
    }
    return 0;
}

// ---------------------------------------------------------------- record
struct RecordOptions {
    std::string source, duration = "1h", out;
    ReplayOptions replay;
    bool quiet = false;
};

int run_record(const RecordOptions &o)
{
    const double seconds = parse_duration(o.duration);
    Source src(o.source, true, o.replay);
    // zlib writes gzip for .gz and plain text ("T": transparent) otherwise.
    const bool gz = o.out.size() > 3 && o.out.compare(o.out.size() - 3, 3, ".gz") == 0;
    gzFile f = gzopen(o.out.c_str(), gz ? "wb6" : "wT");
    if (!f)
        throw CommandError{2, o.out + ": cannot create"};
    // Preamble (the rate), then the header: files gyrf itself reads back.
    if (src.rate() > 0)
        gzprintf(f, "Fs,%s\n", shortest(src.rate()).c_str());
    gzprintf(f, "# gyrf record of %s, unit %s\n", o.source.c_str(), src.unit().c_str());
    gzprintf(f, "t");
    for (const auto &name : src.names())
        gzprintf(f, ",%s", name.c_str());
    gzprintf(f, "\n");
    g_stop = false;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    std::vector<double> t, v;
    std::size_t total = 0;
    double t0 = -1.0;
    // The compressed stream is flushed (Z_SYNC_FLUSH: byte-aligned, readable
    // up to there) at most 1 s apart, so a recorder killed with SIGKILL or a
    // power cut loses at most the last second; each write is checked, so a
    // full disk stops the recording at once with the reason.
    auto last_flush = std::chrono::steady_clock::now();
    bool closed = false;
    auto fail = [&](const char *what) {
        int zerr = 0;
        const char *zmsg = gzerror(f, &zerr);
        const std::string why = zerr == Z_ERRNO ? std::strerror(errno) : zmsg;
        gzclose(f);
        closed = true;
        throw CommandError{1, o.out + ": " + what + " failed after " + std::to_string(total) + " rows: " + why +
                                  " (the rows before it are complete)"};
    };
    // A live source records for --duration of wall-clock time (a silent or
    // stalled device cannot stretch it); a replayed file for that much of
    // its own time line (exactly rate x duration rows).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    auto wait_ms = [&] {
        const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
        return static_cast<int>(std::min(200.0, std::max(0.0, left * 1000.0)));
    };
    try {
        while (!g_stop && (src.replay() || std::chrono::steady_clock::now() < deadline) && src.read(t, v, wait_ms())) {
            for (std::size_t k = 0; k < t.size(); ++k) {
                if (t0 < 0)
                    t0 = t[k];
                if (src.replay() && t[k] - t0 >= seconds) {
                    g_stop = true;
                    break;
                }
                // Shortest forms that read back to the same doubles.
                std::string row = shortest(t[k]);
                for (std::size_t a = 0; a < src.axes(); ++a)
                    row += "," + shortest(v[k * src.axes() + a]);
                row += "\n";
                if (gzwrite(f, row.data(), static_cast<unsigned>(row.size())) != static_cast<int>(row.size()))
                    fail("write");
                ++total;
            }
            const auto now = std::chrono::steady_clock::now();
            if (now - last_flush >= std::chrono::seconds(1)) {
                if (gzflush(f, Z_SYNC_FLUSH) != Z_OK)
                    fail("flush");
                last_flush = now;
            }
        }
    } catch (...) {
        if (!closed)
            gzclose(f); // what was recorded stays a valid file
        throw;
    }
    // gzclose flushes and writes the gzip trailer: the file is complete.
    errno = 0;
    if (const int rc = gzclose(f); rc != Z_OK)
        throw CommandError{1, o.out + ": closing failed after " + std::to_string(total) + " rows: " +
                                  (rc == Z_ERRNO && errno ? std::strerror(errno) : "zlib error " + std::to_string(rc))};
    if (!o.quiet)
        std::cerr << "gyrf: recorded " << total << " samples to " << o.out << "\n";
    return 0;
}

// ---------------------------------------------------------------- live
struct LiveOptions {
    std::string source, method = "rpf", ar, calibrate = "30s";
    ReplayOptions replay;
    double q = 0.0, r = -1.0;
    std::size_t particles = 200, every = 1;
    std::uint64_t seed = 1;
    bool quiet = false, fast = false;
};

int run_live(const LiveOptions &o)
{
    const gyrf_method method = method_of(o.method);
    Source src(o.source, !o.fast, o.replay);
    // Ctrl-C and SIGTERM end it cleanly, from the calibration on.
    g_stop = false;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    const std::size_t axes = src.axes();
    std::vector<double> t, v;
    // The model: given, or identified per axis (ML) on a calibration stretch.
    std::vector<Model> models(axes);
    std::vector<double> mean(axes, 0.0);
    std::vector<std::vector<double>> calib(axes);
    std::vector<double> calib_t;
    if (!o.ar.empty()) {
        if (!(o.q > 0.0) || !(o.r >= 0.0))
            throw CommandError{2, "--ar needs --q > 0 and --r >= 0"};
        for (auto &m : models)
            m = Model{parse_list(o.ar, "--ar"), o.q, o.r};
    } else {
        const double need = parse_duration(o.calibrate, "--calibrate");
        if (!o.quiet)
            std::cerr << "gyrf: calibrating on " << need << " s of data (keep the gyro still)\n";
        while (!g_stop && src.read(t, v)) {
            for (std::size_t k = 0; k < t.size(); ++k) {
                calib_t.push_back(t[k]);
                for (std::size_t a = 0; a < axes; ++a)
                    calib[a].push_back(v[k * axes + a]);
            }
            if (!calib_t.empty() && calib_t.back() - calib_t.front() >= need)
                break;
        }
        if (calib_t.size() < 64)
            throw CommandError{1, o.source + ": too few samples to calibrate (" + std::to_string(calib_t.size()) + ")"};
        const double rate = src.rate() > 0 ? src.rate() : (calib_t.size() - 1) / (calib_t.back() - calib_t.front());
        for (std::size_t a = 0; a < axes; ++a) {
            for (double x : calib[a])
                mean[a] += x / static_cast<double>(calib[a].size());
            std::vector<double> y = calib[a];
            for (double &x : y)
                x -= mean[a];
            models[a] = identify_filter_model(o.source, y, rate, is_particle(method), o.quiet, 0); // --calibrate bounds it
        }
    }
    // The filter's sample period: the source's rate, else the one measured
    // on the calibration stretch; never a guess.
    double rate = src.rate();
    if (!(rate > 0.0)) {
        if (calib_t.size() < 2 || !(calib_t.back() > calib_t.front()))
            throw CommandError{2, o.source + ": the source's rate is unknown: give it (serial:...&rate=HZ, --rate for "
                                             "a file) or let live calibrate (no --ar)"};
        rate = static_cast<double>(calib_t.size() - 1) / (calib_t.back() - calib_t.front());
        if (!o.quiet)
            std::cerr << "gyrf: rate measured on the calibration: " << shortest(rate) << " Hz\n";
    }
    std::vector<std::unique_ptr<Estimator>> est;
    for (const auto &m : models)
        est.push_back(std::make_unique<Estimator>(method, m, rate, o.particles, o.seed, GYRF_RESAMPLE_SYSTEMATIC, 0.5));
    std::printf("t");
    for (std::size_t a = 0; a < axes; ++a)
        std::printf(",measurement%zu,estimate%zu,std%zu", a, a, a);
    std::printf("\n");
    gyrf_state s;
    s.struct_size = sizeof s;
    std::size_t k_out = 0;
    std::vector<bool> warned(axes, false);
    std::vector<std::uint64_t> skipped(axes, 0);
    auto filter_block = [&](const std::vector<double> &tb, const std::vector<double> &vb) {
        for (std::size_t k = 0; k < tb.size(); ++k) {
            const bool print = (k_out++ % o.every) == 0;
            std::string row;
            if (print)
                row = shortest(tb[k]);
            for (std::size_t a = 0; a < axes; ++a) {
                const double y = vb[k * axes + a] - mean[a];
                if (gyrf_push_sample(est[a]->g, tb[k], &y) != GYRF_OK) {
                    // A time stamp not after the last one (or a gap the model
                    // cannot bridge): the sample is left out, said once as it
                    // happens and counted at the end.
                    if (skipped[a]++ == 0) {
                        std::fflush(stdout);
                        std::cerr << "gyrf: warning: axis " << a << ": sample at t = " << shortest(tb[k])
                                  << " s left out: " << gyrf_last_error(est[a]->g) << "\n";
                    }
                    if (print)
                        row += "," + shortest(vb[k * axes + a]) + ",,";
                    continue;
                }
                gyrf_estimate(est[a]->g, 0, &s);
                if (s.collapsed_steps > 0 && !warned[a]) { // once per axis as it happens; the totals at the end
                    warned[a] = true;
                    std::fflush(stdout);
                    std::cerr << "gyrf: warning: axis " << a << ": the particle cloud collapsed at t = " << tb[k]
                              << " s (std reported at the model's posterior floor)\n";
                }
                if (print)
                    row += "," + shortest(vb[k * axes + a]) + "," + shortest(s.drift + mean[a]) + "," + shortest(s.drift_std);
            }
            if (print)
                std::fputs((row + "\n").c_str(), stdout);
        }
        std::fflush(stdout);
    };
    if (!calib_t.empty()) { // the calibration stretch is filtered too
        std::vector<double> cv;
        for (std::size_t k = 0; k < calib_t.size(); ++k)
            for (std::size_t a = 0; a < axes; ++a)
                cv.push_back(calib[a][k]);
        filter_block(calib_t, cv);
    }
    while (!g_stop && src.read(t, v))
        filter_block(t, v);
    std::fflush(stdout);
    for (std::size_t a = 0; a < axes; ++a) {
        if (gyrf_estimate(est[a]->g, 0, &s) == GYRF_OK)
            report_collapse("axis " + std::to_string(a), method, s);
        if (skipped[a] > 0)
            std::cerr << "gyrf: warning: axis " << a << ": " << skipped[a]
                      << " samples left out (time stamps not increasing; their rows have an empty estimate)\n";
    }
    return 0;
}


// ---------------------------------------------------------------- monitor
struct MonitorOptions {
    std::string source, baseline, sensor = "gyroscope", units = "rad/s", topic;
    ReplayOptions replay;
    double false_alarms = 0.01, window = 1.0, horizon = 3600.0;
    bool json = false, fast = false, quiet = false;
};

const char *verdict_word(int v)
{
    return v == GYRF_MONITOR_DEGRADED ? "degraded" : v == GYRF_MONITOR_CONSISTENT ? "consistent" : "undecided";
}

std::string fault_words(unsigned f)
{
    std::string out;
    const struct {
        unsigned bit;
        const char *word;
    } kWords[] = {{GYRF_MONITOR_STUCK, "stuck"},        {GYRF_MONITOR_SATURATED, "saturated"},
                  {GYRF_MONITOR_BIAS_STEP, "bias-step"}, {GYRF_MONITOR_TIME_STOPPED, "time-stopped"},
                  {GYRF_MONITOR_MOTION, "motion"},       {GYRF_MONITOR_GAP, "gap"}};
    for (const auto &w : kWords)
        if (f & w.bit)
            out += (out.empty() ? "" : ",") + std::string(w.word);
    return out.empty() ? "-" : out;
}

const char *const kTermNames[3] = {"N", "B", "K"};

std::string three_digits(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

int run_monitor(const MonitorOptions &o)
{
    // The baseline: gyrf imu's JSON file, its axes of the sensor asked.
    std::FILE *f = std::fopen(o.baseline.c_str(), "rb");
    if (!f)
        throw CommandError{2, o.baseline + ": " + std::strerror(errno)};
    std::string text;
    char buf[65536];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;)
        text.append(buf, n);
    std::fclose(f);
    // A bag or flight log by its path, as every command takes one.
    std::string spec = o.source;
    if (spec.rfind("iio:", 0) != 0 && spec.rfind("serial:", 0) != 0 && spec.rfind("bag:", 0) != 0 && is_bag_path(spec))
        spec = "bag:" + spec;
    if (!o.topic.empty()) {
        if (spec.rfind("bag:", 0) != 0)
            throw CommandError{2, "--topic " + o.topic + ": " + o.source + " is not a bag or flight log"};
        spec += (spec.find('?') == std::string::npos ? "?topic=" : "&topic=") + o.topic;
    }
    // The baseline's axes of the sensor asked, by name, with their sensor: the
    // columns a text recording is read by, and the axes --units scales. (The
    // library reads the file itself; a malformed one is refused there.)
    std::vector<std::pair<std::string, std::string>> baseline_axes; // (axis, sensor)
    {
        const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
        if (j.is_object() && j.contains("axes") && j["axes"].is_array())
            for (const auto &a : j["axes"]) {
                const std::string sensor = a.value("sensor", std::string()); // as the library filters them
                if (o.sensor == "all" || sensor == o.sensor)
                    baseline_axes.emplace_back(a.value("axis", std::string()), sensor);
            }
    }
    // A text recording without --column: the columns the baseline's axes name, when it has them all.
    ReplayOptions replay = o.replay;
    if (replay.column.empty() && spec.rfind("iio:", 0) != 0 && spec.rfind("serial:", 0) != 0 &&
        spec.rfind("bag:", 0) != 0 && spec != "-" && !baseline_axes.empty()) {
        const std::vector<std::string> header = read_header(spec);
        std::string list;
        bool all = true;
        for (const auto &[name, sensor] : baseline_axes) {
            all = all && std::find(header.begin(), header.end(), name) != header.end();
            list += (list.empty() ? "" : ",") + name;
        }
        if (all)
            replay.column = list;
    }
    Source src(spec, !o.fast, replay);
    gyrf_monitor_config c{};
    c.struct_size = sizeof c;
    c.rate_hz = src.rate() > 0.0 ? src.rate() : 0.0; // 0: the baseline's
    c.false_alarms_per_hour = o.false_alarms;
    c.window_s = o.window;
    c.horizon_s = o.horizon;
    gyrf_monitor *m = nullptr;
    if (gyrf_monitor_create_json(&m, &c, text.c_str(), o.sensor == "all" ? "" : o.sensor.c_str()) != GYRF_OK)
        throw CommandError{2, o.baseline + ": " + gyrf_monitor_open_error()};
    std::unique_ptr<gyrf_monitor, void (*)(gyrf_monitor *)> hold(m, gyrf_monitor_destroy);
    std::size_t axes = 0;
    gyrf_monitor_axes(m, &axes);
    // The source's channels the baseline's axes name (gyro_x = gyro_x), else in order.
    const std::vector<std::string> &names = src.names();
    std::vector<std::size_t> column(axes);
    for (std::size_t a = 0; a < axes; ++a) {
        const std::string want = gyrf_monitor_axis_name(m, a);
        std::size_t found = names.size();
        for (std::size_t k = 0; k < names.size(); ++k)
            if (names[k] == want)
                found = k;
        if (found == names.size()) {
            if (names.size() < axes)
                throw CommandError{2, o.source + ": " + std::to_string(names.size()) + " channel(s) for the baseline's " +
                                          std::to_string(axes) + " " + o.sensor + " axes"};
            found = a;
        }
        column[a] = found;
    }
    // --units deg/s scales the gyro axes only (an accelerometer's are m/s^2 as the baseline's).
    std::vector<double> to_si(axes, 1.0);
    if (o.units == "deg/s")
        for (std::size_t a = 0; a < axes; ++a) {
            bool gyro = true;
            for (const auto &[name, sensor] : baseline_axes)
                if (name == gyrf_monitor_axis_name(m, a))
                    gyro = sensor != "accelerometer";
            to_si[a] = gyro ? M_PI / 180.0 : 1.0;
        }
    g_stop = false;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    std::vector<double> t, v, row(axes);
    std::vector<gyrf_monitor_event> events(256);
    std::uint64_t seen_windows = 0;
    gyrf_monitor_axis_report r{};
    r.struct_size = sizeof r;
    auto print_events = [&] {
        size_t count = 0;
        do {
            gyrf_monitor_take_events(m, events.data(), events.size(), &count, nullptr);
            for (size_t i = 0; i < count; ++i) {
                const gyrf_monitor_event &e = events[i];
                const std::string axis = e.axis < 0 ? "all" : gyrf_monitor_axis_name(m, static_cast<std::size_t>(e.axis));
                static const char *const kKinds[] = {"verdict",   "stuck",     "stuck-end",    "saturation",
                                                     "saturation-end", "bias-step", "time-stopped", "time-resumed",
                                                     "motion",    "motion-end"};
                if (o.json) {
                    nlohmann::json j{{"type", "event"}, {"t_s", e.t_s}, {"axis", axis}, {"kind", kKinds[e.kind]}};
                    if (e.kind == GYRF_MONITOR_EVENT_VERDICT) {
                        j["term"] = kTermNames[e.term];
                        j["verdict"] = verdict_word(e.verdict);
                        j["factor"] = e.value;
                    } else if (e.kind == GYRF_MONITOR_EVENT_BIAS_STEP || e.kind == GYRF_MONITOR_EVENT_SATURATION_START) {
                        j["value"] = e.value;
                    }
                    std::printf("%s\n", j.dump().c_str());
                } else if (e.kind == GYRF_MONITOR_EVENT_VERDICT) {
                    std::printf("event t=%.1f s %s %s %s (x%.3g)\n", e.t_s, axis.c_str(), kTermNames[e.term],
                                verdict_word(e.verdict), e.value);
                } else {
                        if (e.kind == GYRF_MONITOR_EVENT_BIAS_STEP || e.kind == GYRF_MONITOR_EVENT_SATURATION_START)
                        std::printf("event t=%.1f s %s %s %.4g\n", e.t_s, axis.c_str(), kKinds[e.kind], e.value);
                    else
                        std::printf("event t=%.1f s %s %s\n", e.t_s, axis.c_str(), kKinds[e.kind]);
                }
            }
        } while (count == events.size());
    };
    auto print_window = [&](double end_s) {
        if (o.json) {
            nlohmann::json j{{"type", "window"}, {"t_s", end_s}, {"axes", nlohmann::json::array()}};
            for (std::size_t a = 0; a < axes; ++a) {
                gyrf_monitor_report(m, a, &r);
                nlohmann::json x{{"axis", gyrf_monitor_axis_name(m, a)}, {"faults", fault_words(r.faults)}};
                for (int k = 0; k < 3; ++k) {
                    nlohmann::json term{{"verdict", verdict_word(r.verdict[k])}, {"tau_s", r.tau_s[k]}};
                    if (r.tau_s[k] > 0.0) {
                        term["estimate"] = r.estimate[k];
                        term["ci95"] = {r.low[k], r.high[k]};
                        term["factor"] = r.factor[k];
                        term["factor_ci95"] = {r.factor_low[k], r.factor_high[k]};
                        term["decidable_in_s"] = std::isfinite(r.decidable_in_s[k]) ? nlohmann::json(r.decidable_in_s[k])
                                                                                     : nlohmann::json(nullptr);
                    }
                    x[kTermNames[k]] = term;
                }
                j["axes"].push_back(x);
            }
            std::printf("%s\n", j.dump().c_str());
            return;
        }
        std::string line = "t=" + shortest(end_s) + " s";
        for (std::size_t a = 0; a < axes; ++a) {
            gyrf_monitor_report(m, a, &r);
            line += std::string(" | ") + gyrf_monitor_axis_name(m, a);
            for (int k = 0; k < 3; ++k) {
                if (!(r.tau_s[k] > 0.0))
                    continue;
                line += std::string(" ") + kTermNames[k] + " " +
                        (r.verdict[k] == GYRF_MONITOR_DEGRADED ? "DEGRADED x" + three_digits(r.factor[k])
                         : r.verdict[k] == GYRF_MONITOR_CONSISTENT ? "ok"
                                                                   : "? (" + shortest(std::round(r.decidable_in_s[k])) + " s)");
            }
            if (r.faults)
                line += " [" + fault_words(r.faults) + "]";
        }
        std::printf("%s\n", line.c_str());
    };
    while (!g_stop && src.read(t, v)) {
        for (std::size_t k = 0; k < t.size(); ++k) {
            for (std::size_t a = 0; a < axes; ++a)
                row[a] = v[k * src.axes() + column[a]] * to_si[a];
            gyrf_monitor_push(m, static_cast<std::int64_t>(std::llround(t[k] * 1e9)), row.data());
            std::uint64_t windows = 0;
            double end_s = 0.0;
            gyrf_monitor_windows(m, &windows, &end_s);
            if (windows != seen_windows) {
                seen_windows = windows;
                print_events();
                print_window(end_s);
            }
        }
        std::fflush(stdout);
    }
    print_events();
    std::fflush(stdout);
    int worst = 0;
    unsigned faults = 0;
    gyrf_monitor_worst(m, &worst, &faults);
    if (!o.quiet)
        std::cerr << "gyrf: monitor: " << seen_windows << " windows; worst: "
                  << (worst == 2 ? "a fault (" + fault_words(faults) + ")" : worst == 1 ? std::string("a term degraded")
                                                                                        : std::string("none"))
                  << "\n";
    return worst == 2 ? 4 : worst == 1 ? 3 : 0;
}

// --column/--time-column/--scale/--rate for a replayed file, as every
// file-reading command takes them.
void add_replay_options(CLI::App *cmd, ReplayOptions &r)
{
    cmd->add_option("--column", r.column,
                    "Replayed file: column(s) by index or name (default: a gyrf recording whole, else the first numeric)");
    cmd->add_option("--time-column", r.time_column, "Replayed file: time stamps in s (default t in a gyrf recording)");
    cmd->add_option("--scale", r.scale, "Replayed file: multiply raw values, e.g. 0.05 or 1/131");
    cmd->add_option("--rate", r.rate, "Replayed file: sample rate in Hz (default: its Fs preamble, else its time stamps)")
        ->check(kPositiveFinite);
    cmd->add_option("--no-data-timeout", r.no_data_timeout,
                    "Live source: end with an error after this long without a sample (default 10s)");
}

} // namespace

// SOURCE's help, with the serial protocols the library has.
static std::string source_help()
{
    std::string protos;
    for (int i = 0; const char *p = gyrf_protocol_name(i); ++i)
        protos += std::string(i ? "|" : "") + p;
    return "iio:NAME|N, serial:PATH?baud=B&proto=" + protos + ", bag:FILE?topic=T, or a recording";
}

void add_devices_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<DevicesOptions>();
    CLI::App *cmd = app.add_subcommand("devices", "List the IIO gyros the kernel exposes");
    cmd->add_option("--sysfs", o->sysfs, "IIO devices folder (default /sys/bus/iio/devices)")
        ->each([o](const std::string &) { o->sysfs_given = true; });
    cmd->add_flag("--json", o->json, "Print a JSON array");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_devices(*o); }); });
}

void add_record_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<RecordOptions>();
    CLI::App *cmd = app.add_subcommand("record", "Record a gyro (iio:, serial:, or a file replayed) to CSV(.gz)");
    cmd->add_option("SOURCE", o->source, source_help())->required();
    cmd->add_option("--duration", o->duration,
                    "How long: 2h, 30m, 90s of wall-clock time (a replayed file: of its time line; default 1h; "
                    "Ctrl-C or SIGTERM end it cleanly)");
    cmd->add_option("--out", o->out, "Output file; .gz compresses (gzip)")->required();
    add_replay_options(cmd, o->replay);
    cmd->add_flag("--quiet", o->quiet, "No summary on stderr");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_record(*o); }); });
}

void add_live_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<LiveOptions>();
    CLI::App *cmd = app.add_subcommand("live", "Filter a gyro's drift live (CSV on stdout)");
    cmd->add_option("SOURCE", o->source, source_help())->required();
    add_choice_option(cmd, "--method", o->method, gyrf_method_name);
    cmd->add_option("--ar", o->ar, "AR coefficients a1,a2,... (default: identified on --calibrate)");
    cmd->add_option("--q", o->q, "var(w) with --ar");
    cmd->add_option("--r", o->r, "var(v) with --ar");
    cmd->add_option("--calibrate", o->calibrate, "Still stretch the model is identified on (default 30s)");
    cmd->add_option("--particles", o->particles, "particles (default 200)")->check(CLI::Range(1, 10000000));
    add_seed_option(cmd, o->seed);
    cmd->add_option("--every", o->every, "print every N-th sample (default 1)")->check(CLI::Range(1, 1000000));
    cmd->add_flag("--fast", o->fast, "Replay a file as fast as possible (not at its own rate)");
    add_replay_options(cmd, o->replay);
    cmd->add_flag("--quiet", o->quiet, "No messages on stderr");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_live(*o); }); });
}

void add_monitor_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<MonitorOptions>();
    CLI::App *cmd = app.add_subcommand("monitor", "Check a running IMU against its characterisation (exit 3: a term "
                                                  "degraded, 4: a fault)");
    cmd->add_option("SOURCE", o->source, source_help() + ", or a bag or flight log by its path")->required();
    cmd->add_option("--baseline", o->baseline, "gyrf imu's JSON parameter file (imu_params.json)")->required();
    cmd->add_option("--topic", o->topic, "A bag's or flight log's IMU topic (as for every command)");
    cmd->add_option("--sensor", o->sensor, "Baseline axes to monitor: gyroscope (default), accelerometer or all")
        ->check(CLI::IsMember({"gyroscope", "accelerometer", "all"}));
    cmd->add_option("--units", o->units, "Unit of the source's gyro values: rad/s (default) or deg/s")
        ->check(CLI::IsMember({"rad/s", "deg/s"}));
    cmd->add_option("--false-alarms", o->false_alarms, "False alarms per hour of data, per term and axis (default 0.01)")
        ->check(kPositiveFinite);
    cmd->add_option("--window", o->window, "A status line per window of data, s (default 1)")->check(kPositiveFinite);
    cmd->add_option("--horizon", o->horizon, "The tests' sliding horizon, s (default 3600)")->check(kPositiveFinite);
    cmd->add_flag("--json", o->json, "JSON lines: a window object per window, an event object per event");
    cmd->add_flag("--fast", o->fast, "Replay a file or bag as fast as it reads (not at its own rate)");
    add_replay_options(cmd, o->replay);
    cmd->add_flag("--quiet", o->quiet, "No summary on stderr");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_monitor(*o); }); });
}

} // namespace gyrf_tool
