// A progress bar on stderr for work that takes longer than a second: shown
// only when stderr is a terminal and not --quiet, first drawn after 1 s, then
// redrawn at most 10 times a second. Thread-safe: workers call advance().
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <unistd.h>

namespace gyrf_tool {

class Progress {
public:
    Progress(std::string label, std::size_t total, bool quiet)
        : label_(std::move(label)), total_(total ? total : 1), enabled_(!quiet && isatty(STDERR_FILENO)),
          start_(std::chrono::steady_clock::now()), last_(start_)
    {
    }
    ~Progress() { finish(); }
    Progress(const Progress &) = delete;
    Progress &operator=(const Progress &) = delete;

    // n more units done.
    void advance(std::size_t n = 1)
    {
        const std::size_t d = done_ += n;
        if (!enabled_)
            return;
        const auto now = std::chrono::steady_clock::now();
        if (now - start_ < std::chrono::seconds(1))
            return;
        std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
        if (!lock.owns_lock() || (shown_ && now - last_ < std::chrono::milliseconds(100) && d < total_))
            return;
        last_ = now;
        shown_ = true;
        const std::size_t width = 40, filled = width * std::min(d, total_) / total_;
        const double secs = std::chrono::duration<double>(now - start_).count();
        std::fprintf(stderr, "\r%s [%s%s] %3zu %% %6.1f s", label_.c_str(), std::string(filled, '#').c_str(),
                     std::string(width - filled, ' ').c_str(), 100 * std::min(d, total_) / total_, secs);
        std::fflush(stderr);
    }

    // Ends the bar's line (if one was drawn).
    void finish()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (shown_) {
            std::fprintf(stderr, "\n");
            shown_ = false;
        }
    }

private:
    std::string label_;
    std::size_t total_;
    bool enabled_;
    std::atomic<std::size_t> done_{0};
    std::chrono::steady_clock::time_point start_, last_;
    std::mutex mutex_;
    bool shown_ = false;
};

// For one long call with no progress of its own (reading a large file, one
// identification or Allan analysis): after 1 s a ticking "label ... 3.2 s"
// line on stderr, under the same rules as Progress.
class BusyIndicator {
public:
    BusyIndicator(std::string label, bool quiet) : label_(std::move(label))
    {
        if (quiet || !isatty(STDERR_FILENO))
            return;
        thread_ = std::thread([this] {
            const auto start = std::chrono::steady_clock::now();
            while (!stop_) {
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
                const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                if (secs >= 1.0 && !stop_) {
                    std::fprintf(stderr, "\r%s ... %.1f s", label_.c_str(), secs);
                    std::fflush(stderr);
                    shown_ = true;
                }
            }
            if (shown_)
                std::fprintf(stderr, "\n");
        });
    }
    ~BusyIndicator()
    {
        stop_ = true;
        if (thread_.joinable())
            thread_.join();
    }
    BusyIndicator(const BusyIndicator &) = delete;
    BusyIndicator &operator=(const BusyIndicator &) = delete;

private:
    std::string label_;
    std::atomic<bool> stop_{false};
    bool shown_ = false;
    std::thread thread_;
};

} // namespace gyrf_tool
