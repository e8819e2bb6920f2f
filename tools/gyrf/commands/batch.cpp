// gyrf batch: one characterisation per recording of a lot (a directory or a
// list of paths), several at a time, into one table: per unit and axis the
// noise terms with their intervals, the fit's goodness, the record length,
// the verdict against limits and the lot's outliers; with a lot summary and
// a plot of every unit's Allan curve. Format and rules: docs/fleet.md.
//
// Each unit runs in a child process (fork): a recording that crashes its
// reader or runs out of memory ends as that unit's failed row, not as the
// batch's end. Each finished unit is appended to a journal beside the
// output (one JSON line, written in one write and synced), so a batch that
// is killed or interrupted goes on where it stopped when run again.
#include "commands.hpp"
#include "batch_journal.hpp"
#include "batch_unit.hpp"

#include "imu_characterisation.hpp"
#include "bag_input.hpp"
#include "batch_lot.hpp"
#include "common.hpp"
#include "file_set.hpp"
#include "input.hpp"
#include "plot.hpp"

#include <gyrf/gyrf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <climits>
#include <sys/file.h>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <poll.h>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace gyrf_tool {

namespace {

using nlohmann::json;
using namespace batch;

volatile std::sig_atomic_t g_interrupted = 0;
// The locked journal: a child closes its copy at once, so that the lock ends
// with the batch (a killed batch's children would otherwise keep it).
int g_journal_fd = -1;
void on_interrupt(int) { g_interrupted = 1; }

struct Child {
    pid_t pid = -1;
    int out = -1, err = -1;
    std::string out_text, err_text;
    std::size_t unit = 0;
    std::chrono::steady_clock::time_point start;
    bool timed_out = false; // killed by --unit-timeout
};

Child start_child(const Unit &u, std::size_t index, const BatchOptions &o)
{
    int out[2], err[2];
    if (::pipe(out) != 0 || ::pipe(err) != 0)
        throw CommandError{1, std::string("cannot create a pipe: ") + std::strerror(errno)};
    std::cout.flush();
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0)
        throw CommandError{1, std::string("cannot start a worker: ") + std::strerror(errno)};
    if (pid == 0) {
        // The child: its stderr (the reader's warnings) and its result go to
        // the parent; it ends with _exit, leaving the parent's buffers alone.
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
        if (g_journal_fd >= 0)
            ::close(g_journal_fd);
        ::close(out[0]);
        ::close(err[0]);
        ::dup2(err[1], STDERR_FILENO);
        json result;
        try {
            result = characterise(u, o);
            result["status"] = "ok";
        } catch (const CommandError &e) {
            result = {{"status", "failed"}, {"reason", e.message}};
        } catch (const InputError &e) {
            result = {{"status", "failed"}, {"reason", e.what()}};
        } catch (const std::bad_alloc &) {
            result = {{"status", "failed"}, {"reason", "out of memory"}};
        } catch (const std::exception &e) {
            result = {{"status", "failed"}, {"reason", std::string("internal error: ") + e.what()}};
        }
        std::cerr.flush();
        write_fully(out[1], result.dump(-1, ' ', false, json::error_handler_t::replace));
        ::_exit(0);
    }
    ::close(out[1]);
    ::close(err[1]);
    Child c;
    c.pid = pid;
    c.out = out[0];
    c.err = err[0];
    c.unit = index;
    c.start = std::chrono::steady_clock::now();
    return c;
}

// The stderr lines of a child, minus the "gyrf: warning: " prefix.
std::string warnings_of(const std::string &text)
{
    std::string w, line;
    std::istringstream in(text);
    while (std::getline(in, line)) {
        for (const char *prefix : {"gyrf: warning: ", "gyrf: "})
            if (line.rfind(prefix, 0) == 0) {
                line = line.substr(std::strlen(prefix));
                break;
            }
        if (!line.empty())
            w += (w.empty() ? "" : "; ") + line;
    }
    return w;
}

// The journal entry of a finished child (nullopt-like empty json when it was
// stopped by the interrupt and must run again).
json finish_child(Child &c, const Unit &u, const std::string &print, double unit_timeout)
{
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(c.out);
    ::close(c.err);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
    if (WIFSIGNALED(status) && g_interrupted && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM))
        return json();
    json result;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
        result = json::parse(c.out_text, nullptr, false);
    json entry = {{"file", u.path}, {"unit", u.name}, {"options", print}, {"seconds", seconds}};
    entry.update(file_identity(u.path));
    const std::string warnings = warnings_of(c.err_text);
    if (result.is_object() && result.value("status", "") == "ok") {
        entry["status"] = "ok";
        entry["rows"] = result["rows"];
        for (json &r : entry["rows"])
            r["warnings"] = warnings;
        entry["curves"] = result["curves"];
        return entry;
    }
    std::string reason;
    if (c.timed_out)
        reason = "stopped after " + shortest(unit_timeout) + " s, the time limit per unit (--unit-timeout)";
    else if (result.is_object())
        reason = result.value("reason", "failed");
    else if (WIFSIGNALED(status))
        reason = std::string("the analysis crashed: ") + strsignal(WTERMSIG(status)) +
                 (WTERMSIG(status) == SIGKILL ? " (out of memory?)" : "");
    else
        reason = "the analysis ended without a result (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    entry["status"] = "failed";
    entry["rows"] = failed_rows(u, reason);
    entry["rows"][0]["warnings"] = warnings;
    entry["curves"] = json::array();
    return entry;
}

std::string csv_cell(const json &v)
{
    if (v.is_null())
        return "";
    if (v.is_boolean())
        return v.get<bool>() ? "true" : "false";
    if (v.is_number_float())
        return shortest(v.get<double>());
    if (v.is_number())
        return v.dump();
    std::string s = v.is_string() ? v.get<std::string>() : v.dump();
    // A text cell a spreadsheet would evaluate (OWASP, "CSV Injection": a
    // lead of = + - @, tab or carriage return) gets a leading apostrophe,
    // which spreadsheets show as text; the cell is then quoted.
    const bool formula = !s.empty() && std::string("=+-@\t\r").find(s[0]) != std::string::npos;
    if (formula)
        s = "'" + s;
    if (!formula && s.find_first_of(",\"\n\r") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char ch : s)
        q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
}

void write_text(const std::string &path, const std::string &text)
{
    // Written beside (an O_EXCL temp name) and renamed over: a reader never
    // sees half a table, and no symlink is followed.
    write_whole_file(path, text);
}

std::string stem_of(const std::string &out)
{
    const std::size_t dot = out.find_last_of('.'), slash = out.find_last_of('/');
    return dot != std::string::npos && (slash == std::string::npos || dot > slash) ? out.substr(0, dot) : out;
}

void print_summary(const json &lot, const std::vector<json> &rows, std::size_t units, std::size_t failed,
                   std::size_t reused, const BatchOptions &o)
{
    std::size_t pass = 0, marginal = 0, fail = 0;
    std::set<std::string> outlier_units;
    for (const json &r : rows) {
        if (r["status"] != "ok")
            continue;
        pass += r["verdict"] == "pass";
        marginal += r["verdict"] == "marginal";
        fail += r["verdict"] == "fail";
        if (r["outlier"] == true)
            outlier_units.insert(r["unit"].get<std::string>());
    }
    std::printf("gyrf batch: %zu units (%zu from the journal), %zu failed; rows in %s\n", units, reused, failed,
                o.out.c_str());
    if (!o.limits.empty())
        std::printf("limits %s: %zu axis rows pass, %zu marginal, %zu fail\n", o.limits.c_str(), pass, marginal, fail);
    std::printf("%-14s %-8s %-17s %5s %12s %8s\n", "sensor", "axis", "term", "n", "median", "spread");
    for (const json &g : lot["groups"])
        std::printf("%-14s %-8s %-17s %5zu %12.4e %7.1f%%\n", g["sensor"].get<std::string>().c_str(),
                    g["axis"].get<std::string>().c_str(), g["term"].get<std::string>().c_str(),
                    g["count"].get<std::size_t>(), g["median"].get<double>(),
                    100.0 * (g["spread_factor"].get<double>() - 1.0));
    std::printf("outliers (beyond %g spreads): %zu units\n", lot["k_sigma"].get<double>(), outlier_units.size());
    for (const json &x : lot["outliers"])
        std::printf("  %-24s %-8s %-17s %.4e  z = %+.1f\n", x["unit"].get<std::string>().c_str(),
                    x["axis"].get<std::string>().c_str(), x["term"].get<std::string>().c_str(), x["value"].get<double>(),
                    x["z"].get<double>());
}

void lot_plot(const std::string &file, const std::vector<json> &entries, const std::vector<json> &rows,
              const Lot &lot)
{
    std::set<std::pair<std::string, std::string>> outlier_axes;
    for (const json &r : rows)
        if (r["outlier"] == true)
            outlier_axes.insert({r["unit"].get<std::string>(), r["axis"].get<std::string>()});
    LotPlot p;
    p.title = "lot of " + std::to_string(entries.size()) + " units: overlapping Allan deviation";
    for (const char *sensor : {"gyroscope", "accelerometer"}) {
        LotPanel panel;
        panel.sensor = sensor;
        panel.unit = std::string(sensor) == "gyroscope" ? "rad/s" : "m/s^2";
        for (const json &e : entries)
            for (const json &c : e["curves"]) {
                if (c["sensor"] != sensor)
                    continue;
                LotCurve curve;
                curve.tau = c["tau"].get<std::vector<double>>();
                for (const json &d : c["dev"])
                    curve.dev.push_back(d.is_number() ? d.get<double>() : NAN);
                curve.outlier = outlier_axes.count({e["unit"].get<std::string>(), c["axis"].get<std::string>()}) > 0;
                curve.label = e["unit"].get<std::string>() + " " + c["axis"].get<std::string>();
                panel.curves.push_back(std::move(curve));
            }
        if (panel.curves.empty())
            continue;
        for (const char *term : {"bias_instability", "noise_density", "random_walk"}) // (the order of earlier releases)
            if (std::isfinite(lot.limit_max(sensor, term)))
                panel.limits.push_back({term, lot.limit_max(sensor, term)});
        p.panels.push_back(std::move(panel));
    }
    if (p.panels.empty())
        return;
    write_lot_plot(file, p);
}

int run_batch(BatchOptions &o)
{
    if (!ends_with(o.out, ".csv") && !ends_with(o.out, ".json"))
        throw CommandError{2, "--out " + o.out + ": the table's name must end in .csv or .json"};
    const std::string stem = stem_of(o.out);
    if (o.summary.empty())
        o.summary = stem + ".lot.json";
    if (o.plot.empty())
        o.plot = plots_available() ? stem + ".lot.png" : "none";
    if (o.plot != "none")
        check_plot_target(o.plot);
    check_report_target(o.report);
    o.journal = o.out + ".journal";
    Lot lot_of_units(o.limits);
    if (o.jobs == 0)
        o.jobs = static_cast<unsigned>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));

    // The units, in the order given; each file once.
    std::vector<Unit> units = find_units(o.inputs, {o.out, o.journal, o.summary, o.plot, o.report}, o.quiet);
    if (units.empty())
        throw CommandError{2, "no recordings in " + o.inputs.front()};

    // The journal, locked for this batch: a second batch on the same --out
    // is refused instead of interleaving with this one. O_NOFOLLOW: a
    // symlink planted at its name is not written through.
    const int journal_fd = ::open(o.journal.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (journal_fd < 0)
        throw CommandError{1, o.journal + ": cannot write the journal: " + std::strerror(errno) +
                                  (errno == ELOOP ? " (it is a symlink)" : "")};
    struct FdCloser {
        int fd;
        ~FdCloser() { ::close(fd); }
    } journal_closer{journal_fd};
    g_journal_fd = journal_fd;
    if (::flock(journal_fd, LOCK_EX | LOCK_NB) != 0)
        throw CommandError{1, o.journal + ": " +
                                  (errno == EWOULDBLOCK ? std::string("another gyrf batch is writing ") + o.out +
                                                              " (its journal is locked); wait for it or choose another --out"
                                                        : std::string("cannot lock the journal: ") + std::strerror(errno))};
    const std::string print = fingerprint(o);
    std::map<std::string, json> journal = read_journal(o.journal, o.quiet);
    std::vector<json> entries(units.size());
    std::vector<std::size_t> todo;
    std::size_t reused = 0;
    for (std::size_t i = 0; i < units.size(); ++i) {
        const auto it = journal.find(units[i].path);
        if (it != journal.end() && it->second.value("options", "") == print) {
            json id = file_identity(units[i].path);
            if (it->second["size"] == id["size"] && it->second["mtime_ns"] == id["mtime_ns"] &&
                !(o.retry_failed && it->second["status"] != "ok")) {
                entries[i] = it->second;
                for (json &r : entries[i]["rows"])
                    r["unit"] = units[i].name;
                entries[i]["unit"] = units[i].name;
                ++reused;
                continue;
            }
        }
        todo.push_back(i);
    }
    if (!o.quiet && reused > 0)
        std::cerr << "gyrf: batch: " << reused << " of " << units.size() << " units already in " << o.journal
                  << ", " << todo.size() << " to characterise\n";

    struct sigaction sa{};
    sa.sa_handler = on_interrupt;
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);

    std::vector<Child> running;
    std::size_t next = 0, done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while ((next < todo.size() && !g_interrupted) || !running.empty()) {
        while (!g_interrupted && next < todo.size() && running.size() < o.jobs) {
            running.push_back(start_child(units[todo[next]], todo[next], o));
            ++next;
        }
        std::vector<pollfd> fds;
        for (const Child &c : running) {
            fds.push_back({c.out, POLLIN, 0});
            fds.push_back({c.err, POLLIN, 0});
        }
        // Woken at least every 500 ms, and at the next unit's time limit.
        int wait_ms = 500;
        if (o.unit_timeout > 0.0)
            for (const Child &c : running) {
                const double left =
                    o.unit_timeout - std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
                wait_ms = std::min(wait_ms, std::max(1, static_cast<int>(std::ceil(left * 1000.0))));
            }
        if (::poll(fds.data(), fds.size(), wait_ms) < 0 && errno != EINTR)
            throw CommandError{1, std::string("poll: ") + std::strerror(errno)};
        if (g_interrupted)
            for (const Child &c : running)
                ::kill(c.pid, SIGTERM);
        // A unit over its time limit (a reader stuck on a hostile file) is
        // killed and becomes a failed row.
        if (o.unit_timeout > 0.0)
            for (Child &c : running)
                if (!c.timed_out &&
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count() > o.unit_timeout) {
                    ::kill(c.pid, SIGKILL);
                    c.timed_out = true;
                }
        for (std::size_t ci = 0; ci < running.size();) {
            Child &c = running[ci];
            bool eof = false;
            for (int which = 0; which < 2; ++which) {
                const pollfd &p = fds[2 * ci + static_cast<std::size_t>(which)];
                if (!(p.revents & (POLLIN | POLLHUP | POLLERR)))
                    continue;
                char buf[65536];
                const ssize_t r = ::read(p.fd, buf, sizeof buf);
                if (r > 0)
                    (which == 0 ? c.out_text : c.err_text).append(buf, static_cast<std::size_t>(r));
                else if (which == 0 && r == 0)
                    eof = true;
            }
            if (!eof) {
                ++ci;
                continue;
            }
            // Drain what is left of stderr (the child has ended its output).
            char buf[65536];
            ssize_t r;
            const int flags = ::fcntl(c.err, F_GETFL);
            ::fcntl(c.err, F_SETFL, flags | O_NONBLOCK);
            while ((r = ::read(c.err, buf, sizeof buf)) > 0)
                c.err_text.append(buf, static_cast<std::size_t>(r));
            json entry = finish_child(c, units[c.unit], print, o.unit_timeout);
            if (!entry.is_null()) {
                const std::string line = entry.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
                int e = write_fully(journal_fd, line);
                if (e == 0 && ::fdatasync(journal_fd) != 0)
                    e = errno;
                if (e != 0) {
                    // Without its journal the batch cannot be resumed: stop
                    // now, saying why, rather than finish with results kept
                    // nowhere.
                    for (const Child &other : running)
                        if (other.pid != c.pid)
                            ::kill(other.pid, SIGKILL);
                    for (const Child &other : running)
                        if (other.pid != c.pid)
                            ::waitpid(other.pid, nullptr, 0);
                    throw CommandError{1, o.journal + ": cannot write the journal: " + std::strerror(e) + "; " +
                                              std::to_string(reused + done) + " of " + std::to_string(units.size()) +
                                              " units are kept in it, the others run again next time"};
                }
                entries[c.unit] = std::move(entry);
                ++done;
                if (!o.quiet) {
                    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                    std::cerr << "gyrf: batch: " << done << "/" << todo.size() << " " << units[c.unit].name << " "
                              << entries[c.unit]["status"].get<std::string>() << " (" << fmt(el, "%.1f") << " s)\n";
                }
            }
            running.erase(running.begin() + static_cast<std::ptrdiff_t>(ci));
        }
    }
    if (g_interrupted) {
        std::cerr << "gyrf: batch interrupted: " << reused + done << " of " << units.size()
                  << " units are finished and kept in " << o.journal
                  << "; run the same command again to go on from there\n";
        return 130;
    }

    std::vector<json> rows;
    std::size_t failed = 0;
    for (const json &e : entries) {
        failed += e["status"] != "ok";
        for (const json &r : e["rows"])
            rows.push_back(r);
    }
    json lot = lot_of_units.judge(rows, o.k, o.axis_map);
    lot["units"] = units.size();
    lot["failed"] = failed;
    lot["limits"] = o.limits.empty() ? json(nullptr) : json(o.limits);
    lot["failures"] = json::array();
    for (const json &r : rows)
        if (r["status"] != "ok")
            lot["failures"].push_back({{"unit", r["unit"]}, {"file", r["file"]}, {"reason", r["reason"]}});
    if (ends_with(o.out, ".csv")) {
        std::string text;
        for (const std::string &c : row_columns())
            text += (text.empty() ? "" : ",") + c;
        text += "\n";
        for (const json &r : rows) {
            std::string line;
            bool first = true;
            for (const std::string &c : row_columns()) {
                line += (first ? "" : ",") + csv_cell(r.contains(c) ? r[c] : json(nullptr));
                first = false;
            }
            text += line + "\n";
        }
        write_text(o.out, text);
    } else {
        json table = {{"rows", rows}, {"lot", lot}};
        write_text(o.out, table.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
    }
    write_text(o.summary, lot.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
    if (o.plot != "none")
        lot_plot(o.plot, entries, rows, lot_of_units);
    if (!o.report.empty())
        write_text(o.report, lot_of_units.report(entries, ""));
    print_summary(lot, rows, units.size(), failed, reused, o);
    if (failed > 0)
        std::cerr << "gyrf: batch: " << failed << " of " << units.size() << " units failed (their reasons in "
                  << o.out << ")\n";
    // The exit status is the number of failed units (100 for 100 or more).
    return static_cast<int>(std::min<std::size_t>(failed, 100));
}

} // namespace

void add_batch_command(CLI::App &app, int *exit_status)
{
    auto o = std::make_shared<BatchOptions>();
    CLI::App *cmd = app.add_subcommand(
        "batch", "Characterise a lot of recordings in parallel: one row per unit and axis, limits, outliers, resumable");
    cmd->add_option("INPUT", o->inputs,
                    "A directory (every recording below it; a ROS 2 bag folder counts as one) or a list file (one path "
                    "per line; - for stdin)")
        ->required();
    cmd->add_option("--out", o->out, "The table: FILE.csv or FILE.json (the journal FILE.journal beside it)")->required();
    cmd->add_option("--jobs", o->jobs, "Units characterised at once (default: the online cores)")
        ->check(CLI::Range(1u, 1024u));
    cmd->add_option("--limits", o->limits, "Limits to judge each axis against: a YAML file (docs/fleet.md)");
    cmd->add_option("--k", o->k, "Outlier rule: beyond k robust spreads of the lot's median (default: the limits' k_sigma, else 4)")
        ->check(kPositiveFinite);
    cmd->add_option("--axis-map", o->axis_map,
                    "Which sensor axis a channel is in the lot statistics: NAME=AXIS (x, y, z, or none: a group of "
                    "its own), comma-separated; by default a name that names its axis (gyro_x, gx_dps, GyX) is that "
                    "axis (docs/fleet.md)")
        ->delimiter(',');
    cmd->add_option("--summary", o->summary, "The lot summary (JSON; default FILE.lot.json beside --out)");
    cmd->add_option("--plot", o->plot,
                    "The lot plot, every unit's Allan curve with the limits: FILE.png|.svg|.pdf (default FILE.lot.png "
                    "beside --out), or none");
    cmd->add_option("--report", o->report,
                    "A report page: FILE.html, self-contained (the lot plot, a sortable table of the units, the lot "
                    "statistics, each unit's curves and terms)");
    cmd->add_option("--unit-timeout", o->unit_timeout,
                    "Seconds one unit may take before it is stopped and becomes a failed row (default 600; 0: no limit)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--retry-failed", o->retry_failed, "Characterise again the units the journal holds as failed");
    cmd->add_flag("--quiet", o->quiet, "No progress lines on stderr");
    InputOptions &in = o->in;
    cmd->add_option("--column", in.column,
                    "Gyro column(s) of text recordings, comma-separated (default: first numeric). A bag always gives "
                    "its gyro and, when its type has one, its accelerometer");
    cmd->add_option("--accel-column", in.accel_column, "Accelerometer column(s) of text recordings, m/s^2 after --accel-scale");
    cmd->add_option("--accel-scale", in.accel_scale, "Multiply the accelerometer columns, e.g. 9.80665 (g to m/s^2)");
    cmd->add_option("--time-column", in.time_column, "Time column in seconds: the rate and the gaps from the stamps");
    cmd->add_option("--scale", in.scale, "Multiply the gyro columns, e.g. 1/131 or 0.0175");
    cmd->add_option("--units", in.units, "Unit of the (scaled) gyro columns: deg/s or rad/s (a bag's carry theirs)")
        ->check(CLI::IsMember({"deg/s", "rad/s", "none"}));
    cmd->add_option("--rate", in.rate, "Sample rate in Hz when a recording has neither stamps nor an Fs preamble")
        ->check(kPositiveFinite);
    cmd->add_option("--topic", in.topic, "Bag or flight-log topic (default: the only sensor_msgs/Imu topic; a PX4 ULog: sensor_combined, an ArduPilot log: IMU; an instance as NAME/N)");
    cmd->add_option("--field", in.field, "Bag: the gyro vector's field in a vendor message type");
    cmd->callback([o, exit_status] { *exit_status = run_command([&] { return run_batch(*o); }); });
}

} // namespace gyrf_tool
