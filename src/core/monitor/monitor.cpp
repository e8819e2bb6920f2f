#include "monitor/monitor.hpp"

#include "util/error.hpp"

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gyrf::core::monitor {

namespace {

constexpr std::size_t kEventRing = 4096;
// The coefficient factor each term's verdict must be able to see: the
// changes the monitor is sized for (a noise density up by half, a bias
// instability or a random walk doubled).
constexpr double kRho[3] = {1.5, 2.0, 2.0};
constexpr double kMinShare = 0.1;
constexpr double kMinChange_s = 60.0; // the shortest stretch a degradation is judged on
constexpr double kMinMeasuredEdf = 30.0; // below it, the model's AVAR (its fit pools every tau) // a term below this share of the AVAR at every tau is not testable

double z_upper(double tail)
{
    return boost::math::quantile(boost::math::complement(boost::math::normal_distribution<double>(), tail));
}

double coefficient(const AxisBaseline &b, int t)
{
    return t == 0 ? b.noise_density : t == 1 ? b.bias_instability : b.random_walk;
}

} // namespace

Monitor::Monitor(const MonitorConfig &config, std::vector<AxisBaseline> axes) : config_(config)
{
    const MonitorConfig &c = config_;
    if (!(c.rate_hz > 0.0) || !std::isfinite(c.rate_hz))
        fail(ErrorKind::invalid_argument, "the monitor's rate must be > 0 Hz, got " + number_text(c.rate_hz));
    if (!(c.false_alarms_per_hour > 0.0) || !(c.false_alarms_per_hour < 3600.0))
        fail(ErrorKind::invalid_argument,
             "false alarms per hour must be in (0, 3600), got " + number_text(c.false_alarms_per_hour));
    if (!(c.window_s * c.rate_hz >= 2.0) || !std::isfinite(c.window_s))
        fail(ErrorKind::invalid_argument, "the window must hold at least two samples, got " +
                                              number_text(c.window_s) + " s at " + number_text(c.rate_hz) + " Hz");
    if (!(c.horizon_s >= 10.0 * c.window_s) || !std::isfinite(c.horizon_s))
        fail(ErrorKind::invalid_argument, "the horizon must be at least ten windows, got " + number_text(c.horizon_s) + " s");
    if (!(c.random_walk_horizon_s >= c.horizon_s) || !std::isfinite(c.random_walk_horizon_s))
        fail(ErrorKind::invalid_argument, "the random walk's horizon must be at least the horizon, got " +
                                              number_text(c.random_walk_horizon_s) + " s");
    if (!(c.tolerance >= 1.0 && c.tolerance <= 10.0))
        fail(ErrorKind::invalid_argument, "the tolerance must be a factor in [1, 10], got " + number_text(c.tolerance));
    if (!(c.motion_factor >= 0.0))
        fail(ErrorKind::invalid_argument, "motion_factor must be >= 0, got " + number_text(c.motion_factor));
    if (axes.empty())
        fail(ErrorKind::invalid_argument, "the monitor needs at least one axis");
    window_n_ = static_cast<std::size_t>(std::llround(c.window_s * c.rate_hz));
    alpha_window_ = c.false_alarms_per_hour * (static_cast<double>(window_n_) / c.rate_hz) / 3600.0;
    z_step_ = z_upper(alpha_window_ / 2.0);
    axes_.resize(axes.size());
    for (std::size_t i = 0; i < axes.size(); ++i) {
        AxisState &a = axes_[i];
        a.base = std::move(axes[i]);
        if (!(a.base.noise_density > 0.0))
            fail(ErrorKind::invalid_argument, "axis " + a.base.name + ": the baseline's noise density must be > 0");
        double edf;
        baseline_avar(a.base, 1.0 / c.rate_hz, true, a.sigma2_tau0, edf);
        double s2w;
        baseline_avar(a.base, static_cast<double>(window_n_) / c.rate_hz, true, s2w, edf);
        a.step_sigma = std::sqrt(2.0 * s2w);
        a.q = a.base.resolution;
        a.pending.assign(window_n_, 0.0);
        choose_terms(a);
        size_stuck_run(a);
        // The report before the first window: each test's data still needed.
        for (int t = 0; t < 3; ++t)
            if (a.term[t].enabled())
                a.term[t].evaluate(a.report.terms[t]);
    }
    ring_.resize(kEventRing);
}

// Each term at the cluster time that decides soonest: for m = 1, 2, 4, ...
// samples (tau = m / rate), a test sized for a change of rho at its false-
// alarm probability per evaluation (one per pair of clusters, 2 tau, or per
// window, whichever is longer: the rate per hour asked) needs some number of
// pairs for its verdict (term_test.hpp, needed()); the tau whose pairs take
// the least data wins. docs/monitor.md gives the normal approximation of
// that count, 2 (z_a + R z_b)^2 / (R - 1)^2 with R = 1 + (rho^2 - 1) share.
void Monitor::choose_terms(AxisState &a)
{
    const MonitorConfig &c = config_;
    for (int t = 0; t < 3; ++t) {
        if (!(coefficient(a.base, t) > 0.0))
            continue;
        double best_time = INFINITY;
        TermSettings best;
        for (std::size_t m = 1;; m *= 2) {
            const double tau = static_cast<double>(m) / c.rate_hz;
            const double span = t == 2 ? c.random_walk_horizon_s : c.horizon_s;
            const auto horizon = static_cast<std::size_t>(span / (2.0 * tau));
            if (horizon < 64)
                break;
            double share[3];
            term_shares(a.base, tau, share);
            if (share[t] < kMinShare)
                continue;
            TermSettings s;
            s.tau = tau;
            s.m = m;
            s.share = share[t];
            s.rho = kRho[t];
            s.horizon = horizon;
            s.alpha = c.false_alarms_per_hour * std::max(c.window_s, 2.0 * tau) / 3600.0;
            s.tolerance = c.tolerance;
            s.min_length = static_cast<std::size_t>(std::ceil(kMinChange_s / (2.0 * tau)));
            // The measured curve wherever it reaches with a usable EDF: the
            // model's terms miss what the fit left out (a quantisation or a
            // filter at the shortest taus); the model beyond it.
            double measured, measured_edf, model, model_edf;
            baseline_avar(a.base, tau, true, measured, measured_edf);
            baseline_avar(a.base, tau, false, model, model_edf);
            const bool use_measured = !a.base.taus.empty() && tau >= a.base.taus.front() / 1.05 &&
                                      tau <= a.base.taus.back() * 1.05 && measured_edf >= kMinMeasuredEdf;
            s.sigma2 = use_measured ? measured : model;
            s.nu0 = use_measured ? measured_edf : model_edf;
            TermTest trial;
            trial.configure(s);
            if (trial.needed() > horizon)
                continue;
            const double time = 2.0 * tau * static_cast<double>(trial.needed());
            if (time < best_time) {
                best_time = time;
                best = s;
            }
        }
        if (std::isfinite(best_time)) {
            a.term[t].configure(best);
            a.report.tau[t] = best.tau;
        }
    }
}

// The run of identical samples that the quantisation makes once in 1 /
// false_alarms_per_hour hours: two successive samples agree with
// probability p = q / (2 sqrt(pi) sigma), sigma^2 the AVAR at one sample
// (E[(y2 - y1)^2] / 2), so a run of L has p^(L-1).
void Monitor::size_stuck_run(AxisState &a) const
{
    const double per_sample = config_.false_alarms_per_hour / (3600.0 * config_.rate_hz);
    double p = a.q > 0.0 ? a.q / (2.0 * std::sqrt(M_PI * a.sigma2_tau0)) : 0.0;
    p = std::min(p, 0.9);
    std::size_t need = 3;
    if (p > 0.0)
        need = std::max<std::size_t>(3, 1 + static_cast<std::size_t>(std::ceil(std::log(per_sample) / std::log(p))));
    a.stuck_needed = need;
    a.report.stuck_run = need;
}

void Monitor::event(double t_s, int axis, EventKind kind, int term, Verdict v, double f)
{
    if (ring_count_ == ring_.size()) {
        ring_head_ = (ring_head_ + 1) % ring_.size();
        --ring_count_;
        ++dropped_;
    }
    ring_[(ring_head_ + ring_count_) % ring_.size()] = Event{t_s, axis, kind, term, v, f};
    ++ring_count_;
}

std::size_t Monitor::take_events(Event *out, std::size_t capacity)
{
    const std::size_t n = std::min(capacity, ring_count_);
    for (std::size_t i = 0; i < n; ++i)
        out[i] = ring_[(ring_head_ + i) % ring_.size()];
    ring_head_ = (ring_head_ + n) % ring_.size();
    ring_count_ -= n;
    return n;
}

void Monitor::push(std::int64_t t_ns, const double *values)
{
    if (!started_) {
        started_ = true;
        t0_ns_ = last_ns_ = t_ns;
    }
    const double t_s = static_cast<double>(t_ns - t0_ns_) * 1e-9;
    if (count_ > 0) { // not the first sample
        if (t_ns <= last_ns_) {
            if (!time_stopped_) {
                time_stopped_ = true;
                event(t_s, -1, EventKind::time_stopped);
                faults_seen_ |= kFaultTimeStopped;
                worst_ = 2;
            }
            window_flags_ |= kFaultTimeStopped;
        } else {
            if (time_stopped_) {
                time_stopped_ = false;
                event(t_s, -1, EventKind::time_resumed);
            }
            // Samples lost: the stamps run ahead of the samples counted by
            // more than 1.5 periods plus four times the stamps' usual
            // wander (host stamps of buffered bursts wander by tens of
            // periods and lose nothing); no cluster may span it.
            const double lag = static_cast<double>(t_ns - t0_ns_) * 1e-9 * config_.rate_hz - static_cast<double>(count_);
            const double dev = lag - lag_ref_;
            if (std::abs(dev) > 1.5 + 4.0 * wander_) {
                if (dev > 0.0)
                    gap_ = true;
                lag_ref_ = lag; // counted from here on
            } else {
                wander_ += (std::abs(dev) - wander_) * 1e-3;
            }
            last_ns_ = t_ns;
        }
    }
    ++count_;
    moving_in_window_ = moving_in_window_ || moving_;
    for (std::size_t i = 0; i < axes_.size(); ++i) {
        AxisState &a = axes_[i];
        const double v = values[i];
        if (in_window_ > 0 || windows_ > 0) {
            const double step = std::abs(v - a.last_value);
            if (step == 0.0) {
                if (++a.run >= a.stuck_needed && !a.stuck) {
                    a.stuck = true;
                    event(t_s, static_cast<int>(i), EventKind::stuck_start);
                    faults_seen_ |= kFaultStuck;
                    worst_ = 2;
                }
            } else {
                if (a.stuck) {
                    a.stuck = false;
                    event(t_s, static_cast<int>(i), EventKind::stuck_end);
                }
                a.run = 1;
                if (a.base.resolution == 0.0 && (a.q == 0.0 || step < a.q))
                    a.q = step; // the smallest step seen: the quantisation, as far as the data tell
            }
            if (in_window_ > 0)
                a.win_dd += step * step;
        } else {
            a.run = 1;
        }
        if (a.stuck)
            a.win_faults |= kFaultStuck;
        const bool clipped = a.base.full_scale > 0.0 && std::abs(v) >= a.base.full_scale;
        if (clipped && !a.saturated) {
            a.saturated = true;
            event(t_s, static_cast<int>(i), EventKind::saturation_start, -1, Verdict::undecided, v);
            faults_seen_ |= kFaultSaturated;
            worst_ = 2;
        } else if (!clipped && a.saturated) {
            a.saturated = false;
            event(t_s, static_cast<int>(i), EventKind::saturation_end);
        }
        if (a.saturated)
            a.win_faults |= kFaultSaturated;
        a.last_value = v;
        a.win_sum += v;
        a.pending[in_window_] = v;
    }
    window_end_s_ = t_s;
    if (++in_window_ == window_n_)
        end_window();
}

void Monitor::end_window()
{
    const double n = static_cast<double>(window_n_);
    // Motion: on any axis, a sample-to-sample variance or a mean step past
    // motion_factor standard deviations of the baseline's.
    bool motion = moving_in_window_;
    if (config_.motion_factor > 0.0) {
        const double k2 = config_.motion_factor * config_.motion_factor;
        for (AxisState &a : axes_) {
            const double avar0 = a.win_dd / (2.0 * (n - 1.0)); // AVAR at one sample, this window
            const double mean = a.win_sum / n;
            // A gyro's mean step may be a bias step (a fault) or a turn;
            // an accelerometer's is the attitude moving: motion.
            if (avar0 > k2 * a.sigma2_tau0 || (a.base.accelerometer && a.have_prev_mean &&
                                               std::abs(mean - a.prev_mean) > config_.motion_factor * a.step_sigma))
                motion = true;
        }
    }
    if (motion != motion_) {
        event(window_end_s_, -1, motion ? EventKind::motion_start : EventKind::motion_end);
        motion_ = motion;
    }
    unsigned flags = window_flags_ | (motion ? kMotion : 0u) | (gap_ ? kGap : 0u);
    // A bias step: the window's mean against the last standstill window's,
    // two-sided at the false-alarm rate per window.
    for (std::size_t i = 0; i < axes_.size(); ++i) {
        AxisState &a = axes_[i];
        const double mean = a.win_sum / n;
        if (!motion && a.have_prev_mean && !(a.win_faults & (kFaultStuck | kFaultSaturated))) {
            const double step = mean - a.prev_mean;
            // Against the noise the sensor has now: a white noise raised
            // (this window's sample-to-sample AVAR says so at once, before
            // the N test decides) widens the window means' spread, 2 N^2 / tau.
            double sigma = a.step_sigma;
            const double tau0 = 1.0 / config_.rate_hz, tw = n / config_.rate_hz;
            // (The larger of this window's and the recent windows' level:
            // one window's is known to only sqrt(2 / n).)
            const double avar0_now = a.win_dd / (2.0 * (n - 1.0));
            a.avar0_recent = a.avar0_recent > 0.0 ? a.avar0_recent + 0.1 * (avar0_now - a.avar0_recent) : avar0_now;
            const double n_now2 = std::max(avar0_now, a.avar0_recent) * tau0, n02 = a.sigma2_tau0 * tau0;
            if (n_now2 > n02)
                sigma = std::sqrt(sigma * sigma + 2.0 * (n_now2 - n02) / tw);
            if (std::abs(step) > z_step_ * sigma) {
                a.win_faults |= kFaultBiasStep;
                event(window_end_s_, static_cast<int>(i), EventKind::bias_step, -1, Verdict::undecided, step);
                faults_seen_ |= kFaultBiasStep;
                worst_ = 2;
            }
        }
        if (!motion) {
            a.prev_mean = mean;
            a.have_prev_mean = true;
        }
    }
    bool clean = !motion && !gap_ && !(window_flags_ & kFaultTimeStopped);
    for (const AxisState &a : axes_)
        clean = clean && !(a.win_faults & (kFaultStuck | kFaultSaturated | kFaultBiasStep));
    ++windows_;
    for (std::size_t i = 0; i < axes_.size(); ++i) {
        AxisState &a = axes_[i];
        for (int t = 0; t < 3; ++t) {
            TermTest &tt = a.term[t];
            if (!tt.enabled())
                continue;
            if (clean)
                for (std::size_t k = 0; k < window_n_; ++k)
                    tt.push(a.pending[k]);
            else
                tt.interrupt();
            TermResult &r = a.report.terms[t];
            tt.evaluate(r);
            const double base = coefficient(a.base, t);
            a.report.estimate[t] = r.factor * base;
            a.report.low[t] = r.factor_low * base;
            a.report.high[t] = r.factor_high * base;
            if (r.verdict != a.last[t]) {
                event(window_end_s_, static_cast<int>(i), EventKind::verdict, t, r.verdict, r.factor);
                a.last[t] = r.verdict;
            }
            if (r.verdict == Verdict::degraded)
                worst_ = std::max(worst_, 1);
        }
        a.report.faults = a.win_faults | flags;
        // The quantisation learnt so far sizes the stuck run.
        if (a.base.resolution == 0.0)
            size_stuck_run(a);
        a.win_sum = 0.0;
        a.win_dd = 0.0;
        a.win_faults = a.stuck ? kFaultStuck : 0u;
        if (a.saturated)
            a.win_faults |= kFaultSaturated;
    }
    last_flags_ = flags;
    window_flags_ = time_stopped_ ? kFaultTimeStopped : 0u; // a stopped time line carries into the next window
    in_window_ = 0;
    gap_ = false;
    moving_in_window_ = moving_;
}

} // namespace gyrf::core::monitor
