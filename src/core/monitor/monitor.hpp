// The IMU health monitor: is a running sensor still the one its baseline
// characterised? Per axis, three sequential tests (term_test.hpp) of the
// noise terms N, B, K at cluster times chosen for the quickest verdict, and
// checks that need no statistics: stuck output (a run of identical samples
// longer than the quantisation explains), saturation (samples at the full
// scale), a bias step (a window mean away from the last by more than the
// baseline's AVAR at the window allows), a time line that stopped or went
// back. Samples are judged a window at a time: a window with motion (the
// caller says so, or a sample-to-sample variance or a mean step past
// motion_factor standard deviations on any axis: the built-in standstill
// detector), a gap in the stamps, a stuck or saturated stretch is left out
// of the noise tests (its clusters dropped), so only standstill feeds them.
//
// push() allocates nothing, takes no lock and does no I/O: the window's
// samples go to a buffer sized at construction, the window end works on
// precomputed thresholds. Not thread-safe: one thread pushes and reads.
#pragma once

#include "monitor/baseline.hpp"
#include "monitor/term_test.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core::monitor {

struct MonitorConfig {
    double rate_hz = 0.0;                 // the pushes' sample rate
    double false_alarms_per_hour = 0.01;  // per term and axis
    double window_s = 1.0;                // a report per window of data
    double horizon_s = 3600.0;            // the sliding horizon of the N and B tests
    double random_walk_horizon_s = 21600.0; // the K test's (a random walk shows at long taus)
    double motion_factor = 10.0;          // standard deviations that mean motion; 0: never (the caller says)
    double tolerance = 1.1;               // a term may grow by this factor and stay consistent
};

enum class Term : int { noise_density = 0, bias_instability = 1, random_walk = 2 };

// Fault bits of a window (and of events).
enum : unsigned {
    kFaultStuck = 1u,
    kFaultSaturated = 2u,
    kFaultBiasStep = 4u,
    kFaultTimeStopped = 8u,
    kMotion = 16u, // not a fault: the window was left out as motion
    kGap = 32u,    // not a fault: stamps skipped samples; the window was left out
};

enum class EventKind : int {
    verdict = 0,        // a term's verdict changed (term, verdict, factor)
    stuck_start = 1,
    stuck_end = 2,
    saturation_start = 3,
    saturation_end = 4,
    bias_step = 5,      // factor: the step in units of the axis
    time_stopped = 6,   // a stamp not after the one before
    time_resumed = 7,
    motion_start = 8,
    motion_end = 9,
};

struct Event {
    double t_s = 0.0; // s of data since the first sample
    int axis = -1;    // -1: every axis (time line, motion)
    EventKind kind = EventKind::verdict;
    int term = -1;
    Verdict verdict = Verdict::undecided;
    double factor = 0.0;
};

struct AxisReport {
    TermResult terms[3];
    double estimate[3] = {}, low[3] = {}, high[3] = {}; // N, B, K now: the baseline's times the factor
    double tau[3] = {};                                 // each test's cluster time (0: not tested)
    unsigned faults = 0;                                // the window's bits
    std::size_t stuck_run = 0;                          // samples a stuck run needs
};

class Monitor {
public:
    // Error(invalid_argument) for a rate, window or horizon that is not > 0,
    // a window shorter than two samples, no axes, an axis without N.
    Monitor(const MonitorConfig &config, std::vector<AxisBaseline> axes);

    std::size_t axes() const { return axes_.size(); }
    const AxisBaseline &baseline(std::size_t axis) const { return axes_[axis].base; }
    const MonitorConfig &config() const { return config_; }

    // One sample of every axis at t_ns (values[axes()]). RT-safe.
    void push(std::int64_t t_ns, const double *values);
    // The caller's own standstill detector: samples pushed while moving are
    // left out of the noise tests (faults are still checked).
    void set_moving(bool moving) { moving_ = moving; }

    std::uint64_t windows() const { return windows_; }
    double window_end_s() const { return window_end_s_; }
    const AxisReport &report(std::size_t axis) const { return axes_[axis].report; }
    // The last window's flags common to every axis (motion, gap, time stopped).
    unsigned window_flags() const { return last_flags_; }

    // Events since the last take, oldest first; dropped: those the ring lost.
    std::size_t take_events(Event *out, std::size_t capacity);
    std::uint64_t dropped_events() const { return dropped_; }
    // The worst seen: 0 nothing, 1 a term degraded, 2 a fault.
    int worst() const { return worst_; }
    unsigned faults_seen() const { return faults_seen_; }

private:
    struct AxisState {
        AxisBaseline base;
        TermTest term[3];
        Verdict last[3] = {Verdict::undecided, Verdict::undecided, Verdict::undecided};
        AxisReport report;
        double sigma2_tau0 = 0.0, step_sigma = 0.0;
        double q = 0.0;               // quantisation step (given or the smallest step seen)
        double last_value = 0.0;
        std::size_t run = 0, stuck_needed = 3;
        bool stuck = false, saturated = false;
        double win_sum = 0.0, win_dd = 0.0, prev_mean = 0.0;
        double avar0_recent = 0.0; // the windows' sample-to-sample AVAR, smoothed over about ten
        bool have_prev_mean = false;
        unsigned win_faults = 0;
        std::vector<double> pending; // the window's samples, fed to the tests at its end
    };
    void end_window();
    void event(double t_s, int axis, EventKind kind, int term = -1, Verdict v = Verdict::undecided, double f = 0.0);
    void choose_terms(AxisState &a);
    void size_stuck_run(AxisState &a) const;

    MonitorConfig config_;
    std::vector<AxisState> axes_;
    std::size_t window_n_ = 0, in_window_ = 0;
    double alpha_window_ = 0.0, z_step_ = 0.0;
    std::int64_t t0_ns_ = 0, last_ns_ = 0;
    std::uint64_t count_ = 0;         // samples after the first
    double lag_ref_ = 0.0, wander_ = 0.0; // the stamps' lag on the count, and its usual wander (periods)
    bool started_ = false, time_stopped_ = false, moving_ = false, moving_in_window_ = false, gap_ = false,
         motion_ = false;
    std::uint64_t windows_ = 0;
    double window_end_s_ = 0.0;
    unsigned window_flags_ = 0, last_flags_ = 0, faults_seen_ = 0;
    int worst_ = 0;
    std::vector<Event> ring_;
    std::size_t ring_head_ = 0, ring_count_ = 0;
    std::uint64_t dropped_ = 0;
};

} // namespace gyrf::core::monitor
