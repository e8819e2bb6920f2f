#include "time/stamp_grid.hpp"

#include "util/error.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <string>

// Method. Two kinds of stamp series reach a reader.
//
// Sensor or driver stamps (a ROS driver's header stamps, an IIO timestamp
// channel, a logger's clock): each stamp near its sample's grid time, with
// jitter (up to +-30 % of the period seen), late stamps that the next ones
// catch up, clock drift, stalls of the sensor and samples lost in transport.
// Here the period is the median step, refined by least squares; each stamp
// takes the grid index nearest to it against an origin that follows the
// stamps slowly (drift); a late stamp rounded onto the next sample's index is
// put back by the stamp after it (indices strictly increase: a backward pass
// takes min(index, next index - 1)); a sequence counter's jump of j forces
// j - 1 indices. Then least squares of stamps on indices, twice.
//
// Host stamps of buffered bursts (a USB or serial link read by a busy host):
// ten samples 2 ms apart, then a 300 ms wait, while the sensor samples evenly;
// a long step is not yet a gap. What gives a gap away is that every sample
// after it is late for good: the lateness l_k = t_k - T (k + missing before
// k) is bounded below by the link's latency, so its minimum over a window
// longer than a burst (the floor) stays flat where nothing is missing and
// rises by the hole's length at a gap.
//  1. T from the median slope over (n/8)-sample lags (robust to a few gaps);
//     W, the floor window, 32 times the 99.5 % quantile of the steps (at
//     least 64 samples).
//  2. The floor's rise, in periods, at every step over 1.5 T (candidates)
//     and at probe rows every W/4 (its noise: median and MAD of the probes).
//     A candidate rising more than max(0.5, |median| + 8 MAD) is a gap of
//     round(rise) samples, put at the largest step within W of it. Of
//     candidates closer than W only the largest rise is taken per round;
//     rises are then measured again with the gaps taken out.
//  3. T again: the least-squares slope of t_k against k plus the samples
//     missing before k; 2-3 twice.
// A series is taken for bursts when over a fifth of its steps are shorter
// than half the long-lag period.
//
// Either way the holes are then split by the sequence counter, where there
// is one, into samples lost (the counter's jump) and a stall (the rest).
// A rate change is refused: a run of 64 steps whose median step is off the
// record's by more than 40 % (not bursts, whose steps say nothing alone).

namespace gyrf::core {

namespace {

double median_of(std::vector<double> v)
{
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

[[noreturn]] void fault(std::size_t *fault_row, std::size_t row, const std::string &what)
{
    if (fault_row)
        *fault_row = row;
    fail(ErrorKind::bad_data, what);
}

// Grid index of each row walked in order: k plus the samples missing before it.
class GridWalk {
public:
    explicit GridWalk(const std::map<std::size_t, std::uint64_t> &gaps) : gaps_(gaps), next_(gaps.begin()) {}
    double index(std::size_t row)
    {
        while (next_ != gaps_.end() && next_->first <= row) {
            missing_ += next_->second;
            ++next_;
        }
        return static_cast<double>(row) + static_cast<double>(missing_);
    }

private:
    const std::map<std::size_t, std::uint64_t> &gaps_;
    std::map<std::size_t, std::uint64_t>::const_iterator next_;
    std::uint64_t missing_ = 0;
};

// Rise of the lateness floor (minimum over the W rows from `row` on, minus
// over the W rows before it), in periods, at each of the ascending `rows`.
// Two sliding-window minima (monotone deques), O(n).
std::vector<double> floor_rises(const std::vector<double> &t, double T, std::size_t W,
                                const std::map<std::size_t, std::uint64_t> &gaps, const std::vector<std::size_t> &rows)
{
    const std::size_t n = t.size();
    std::vector<double> before(rows.size()), after(rows.size());
    // Backward windows [row - W, row), ascending scan.
    {
        GridWalk walk(gaps);
        std::deque<std::pair<std::size_t, double>> q;
        std::size_t r = 0;
        for (std::size_t k = 0; k < n && r < rows.size(); ++k) {
            while (r < rows.size() && rows[r] == k) {
                while (!q.empty() && q.front().first + W < k)
                    q.pop_front();
                before[r++] = q.empty() ? 0.0 : q.front().second;
            }
            const double l = t[k] - T * walk.index(k);
            while (!q.empty() && q.back().second >= l)
                q.pop_back();
            q.emplace_back(k, l);
        }
    }
    // Forward windows [row, row + W), descending scan; the samples missing
    // up to each row from the prefix sums of the gaps.
    {
        std::vector<std::pair<std::size_t, std::uint64_t>> prefix; // row, missing before and at row
        std::uint64_t acc = 0;
        for (const auto &g : gaps)
            prefix.emplace_back(g.first, acc += g.second);
        std::deque<std::pair<std::size_t, double>> q;
        std::size_t r = rows.size();
        auto g = prefix.size();
        for (std::size_t k = n; k-- > 0 && r > 0;) {
            while (g > 0 && prefix[g - 1].first > k)
                --g;
            const std::uint64_t missing_here = g == 0 ? 0 : prefix[g - 1].second;
            const double l = t[k] - T * (static_cast<double>(k) + static_cast<double>(missing_here));
            while (!q.empty() && q.back().second >= l)
                q.pop_back();
            q.emplace_back(k, l);
            while (r > 0 && rows[r - 1] == k) {
                while (!q.empty() && q.front().first >= k + W)
                    q.pop_front();
                --r;
                after[r] = q.front().second;
            }
        }
    }
    std::vector<double> rise(rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r)
        rise[r] = rows[r] == 0 ? 0.0 : (after[r] - before[r]) / T;
    return rise;
}


// Least-squares period and origin of t against the grid indices idx.
void fit_line(const std::vector<double> &t, const std::vector<double> &idx, double &T, double &origin)
{
    const std::size_t n = t.size();
    double mean_g = 0.0, mean_t = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        mean_g += (idx[k] - mean_g) / static_cast<double>(k + 1);
        mean_t += (t[k] - mean_t) / static_cast<double>(k + 1);
    }
    double sgt = 0.0, sgg = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double dg = idx[k] - mean_g;
        sgt += dg * (t[k] - mean_t);
        sgg += dg * dg;
    }
    if (sgg > 0.0 && sgt > 0.0)
        T = sgt / sgg;
    origin = mean_t - T * mean_g;
}

// Holes of bursty host stamps: the latency-floor method (steps 1-3 above).
std::map<std::size_t, std::uint64_t> floor_holes(const std::vector<double> &t, const std::vector<double> &steps,
                                                 double T, double burst, const std::vector<std::uint64_t> &forced)
{
    const std::size_t n = t.size();
    std::map<std::size_t, std::uint64_t> gaps;
    std::size_t W = 64;
    for (int pass = 0; pass < 2; ++pass) {
        W = static_cast<std::size_t>(std::min(65536.0, std::max(64.0, std::ceil(32.0 * burst / T))));
        std::vector<std::size_t> candidates, probes;
        for (std::size_t k = 1; k < n; ++k)
            if (steps[k - 1] > 1.5 * T)
                candidates.push_back(k);
        for (std::size_t k = W; k + W <= n; k += std::max<std::size_t>(1, W / 4))
            probes.push_back(k);
        gaps.clear();
        for (std::size_t k = 1; k < n; ++k)
            if (forced[k] > 0)
                gaps[k] = forced[k];
        double threshold = 0.5;
        if (!probes.empty()) {
            const std::vector<double> noise = floor_rises(t, T, W, gaps, probes);
            const double med = median_of(noise);
            std::vector<double> dev(noise.size());
            for (std::size_t i = 0; i < noise.size(); ++i)
                dev[i] = std::abs(noise[i] - med);
            threshold = std::max(0.5, std::abs(med) + 8.0 * 1.4826 * median_of(dev));
        }
        for (int round = 0; round < 16 && !candidates.empty(); ++round) {
            const std::vector<double> rise = floor_rises(t, T, W, gaps, candidates);
            std::vector<std::pair<double, std::size_t>> big;
            for (std::size_t i = 0; i < candidates.size(); ++i)
                if (rise[i] > threshold && std::llround(rise[i]) >= 1)
                    big.emplace_back(rise[i], candidates[i]);
            if (big.empty())
                break;
            std::sort(big.begin(), big.end(), [](const auto &a, const auto &b) { return a.first > b.first; });
            std::vector<std::size_t> taken;
            for (const auto &b : big) {
                if (std::any_of(taken.begin(), taken.end(), [&](std::size_t k) {
                        return (k > b.second ? k - b.second : b.second - k) < W;
                    }))
                    continue;
                taken.push_back(b.second);
                // At the largest step near the candidate: where the time jumped.
                std::size_t at = b.second;
                const std::size_t lo = b.second > W ? b.second - W : 1, hi = std::min(n - 1, b.second + W);
                for (std::size_t k = lo; k <= hi; ++k)
                    if (steps[k - 1] > steps[at - 1])
                        at = k;
                gaps[at] += static_cast<std::uint64_t>(std::llround(b.first));
            }
        }
        std::vector<double> idx(n);
        GridWalk walk(gaps);
        for (std::size_t k = 0; k < n; ++k)
            idx[k] = walk.index(k);
        double origin = 0.0;
        fit_line(t, idx, T, origin);
    }
    return gaps;
}

// Grid indices of sensor or driver stamps (the rounding method above).
std::vector<double> rounded_indices(const std::vector<double> &t, double &T, const std::vector<std::uint64_t> &forced)
{
    const std::size_t n = t.size();
    std::vector<double> idx(n, 0.0);
    double origin = t[0];
    for (int pass = 0; pass < 3; ++pass) {
        // Forward: the nearest index against an origin that follows slowly
        // (a 1/64 share of each residual, clipped to half a period, so a late
        // stamp cannot drag it). Not forced above the previous index here: a
        // late stamp rounded onto its successor's index would push every
        // later one up.
        double phase = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            const double a = std::nearbyint((t[k] - origin - phase) / T);
            idx[k] = a;
            const double r = t[k] - origin - phase - a * T;
            phase += std::clamp(r, -0.5 * T, 0.5 * T) / 64.0;
        }
        // Backward: a late stamp takes the index before its successor's (the
        // counter's lost samples in between), so indices strictly increase.
        for (std::size_t k = n - 1; k-- > 0;)
            idx[k] = std::min(idx[k], idx[k + 1] - 1.0 - static_cast<double>(forced[k + 1]));
        // A hole needs a step to hold it: h missing periods need a step of
        // at least h + 0.3 periods (the stamp before may be up to 0.7 late).
        // A hole where the step is shorter is the grid slipping against a
        // rate that wanders (a host-stamped serial IMU's loop), not a sample
        // missing: the indices after it move back (the counter's losses stay).
        double back = 0.0;
        for (std::size_t k = 1; k < n; ++k) {
            idx[k] -= back;
            const double hole = idx[k] - idx[k - 1] - 1.0;
            const double room = std::max(static_cast<double>(forced[k]), std::floor((t[k] - t[k - 1]) / T - 0.3));
            if (hole > room) {
                back += hole - room;
                idx[k] -= hole - room;
            }
        }
        const double first = idx[0];
        for (double &g : idx)
            g -= first;
        fit_line(t, idx, T, origin);
    }
    return idx;
}

} // namespace

StampGrid fit_stamp_grid(const double *t_in, const std::uint64_t *seq, std::size_t n, std::size_t *fault_row)
{
    if (n < 2)
        fault(fault_row, 0, "at least two time stamps are needed");
    for (std::size_t k = 0; k < n; ++k)
        if (!std::isfinite(t_in[k]))
            fault(fault_row, k, "a time stamp is not a finite number");
    for (std::size_t k = 1; k < n; ++k)
        if (t_in[k] < t_in[k - 1])
            fault(fault_row, k, "time stamps go back (from " + number_text(t_in[k - 1]) + " s to " +
                                    number_text(t_in[k]) + " s)");
    std::vector<double> t(n);
    for (std::size_t k = 0; k < n; ++k)
        t[k] = t_in[k] - t_in[0];
    const double span = t[n - 1];
    if (!(span > 0.0))
        fault(fault_row, n - 1, "all time stamps are equal");

    // Samples lost per the counter, before each row.
    std::vector<std::uint64_t> forced(n, 0);
    if (seq)
        for (std::size_t k = 1; k < n; ++k)
            if (seq[k] > seq[k - 1] + 1)
                forced[k] = seq[k] - seq[k - 1] - 1;

    std::vector<double> steps(n - 1);
    for (std::size_t k = 1; k < n; ++k)
        steps[k - 1] = t[k] - t[k - 1];

    // The long-lag period: robust to gaps and to bursts.
    const std::size_t lag = std::max<std::size_t>(1, (n - 1) / 8);
    const std::size_t count = std::min<std::size_t>(4096, n - lag);
    std::vector<double> slopes(count);
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t k = count > 1 ? i * (n - 1 - lag) / (count - 1) : 0;
        slopes[i] = (t[k + lag] - t[k]) / static_cast<double>(lag);
    }
    double T_lag = median_of(slopes);
    if (!(T_lag > 0.0))
        T_lag = span / static_cast<double>(n - 1);
    std::size_t short_steps = 0;
    for (double s : steps)
        short_steps += s < 0.5 * T_lag;

    StampGrid grid;
    grid.sequence = seq != nullptr;
    grid.bursts = short_steps * 5 > steps.size();
    std::vector<double> idx(n);
    double T = T_lag;
    if (grid.bursts) {
        std::vector<double> sorted = steps;
        const auto q995 = sorted.begin() + static_cast<std::ptrdiff_t>((sorted.size() - 1) * 995 / 1000);
        std::nth_element(sorted.begin(), q995, sorted.end());
        const double burst = *q995;
        const auto holes = floor_holes(t, steps, T, burst, forced);
        GridWalk walk(holes);
        for (std::size_t k = 0; k < n; ++k)
            idx[k] = walk.index(k);
    } else {
        T = median_of(steps);
        if (!(T > 0.0))
            T = T_lag;
        // A change of rate: no one grid holds both parts.
        const std::size_t run = 64;
        auto run_median = [&](std::size_t k) {
            return median_of(std::vector<double>(steps.begin() + static_cast<std::ptrdiff_t>(k),
                                                 steps.begin() + static_cast<std::ptrdiff_t>(k + run)));
        };
        auto off = [&](double m) { return m > 1.4 * T || m < T / 1.4; };
        for (std::size_t k = 0; k + run <= steps.size(); k += run / 2) {
            if (!off(run_median(k)))
                continue;
            // The first run off the rate: its median turns when half of it
            // is past the change, so the change is half a run in.
            std::size_t first = k;
            while (first > 0 && off(run_median(first - 1)))
                --first;
            const std::size_t at = std::min(steps.size(), first + run / 2);
            fault(fault_row, at,
                  "the sample rate changes here: about " + number_text(1.0 / run_median(first)) + " Hz after, " +
                      number_text(1.0 / T) + " Hz over the record (no one grid holds both; split the record)");
        }
        idx = rounded_indices(t, T, forced);
    }
    fit_line(t, idx, T, grid.origin_s);
    grid.period_s = T;

    // Holes, split by the counter into lost samples and stalls.
    for (std::size_t k = 1; k < n; ++k) {
        grid.longest_step_s = std::max(grid.longest_step_s, steps[k - 1]);
        const double d = idx[k] - idx[k - 1] - 1.0;
        if (d < 0.5)
            continue;
        StampHole h;
        h.row = k;
        h.periods = static_cast<std::uint64_t>(std::llround(d));
        h.lost = seq ? std::min(forced[k], h.periods) : h.periods;
        grid.holes.push_back(h);
        if (h.lost > 0) {
            ++grid.gaps;
            grid.missing += h.lost;
            if (h.lost > grid.largest_gap) {
                grid.largest_gap = h.lost;
                grid.largest_gap_row = k;
            }
        }
        if (h.periods > h.lost) {
            ++grid.stalls;
            grid.stall_periods += h.periods - h.lost;
            if (seq)
                grid.longest_stall_s = std::max(grid.longest_stall_s, steps[k - 1]);
        }
    }
    if (!seq)
        grid.stalls = grid.stall_periods = 0;

    // Quality against the grid.
    std::vector<double> off(n);
    double ss = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        off[k] = t[k] - (grid.origin_s + T * idx[k]);
        ss += off[k] * off[k];
        grid.jitter_max_s = std::max(grid.jitter_max_s, std::abs(off[k]));
    }
    grid.jitter_rms = std::sqrt(ss / static_cast<double>(n)) / T;
    const double typical = median_of(off);
    for (double o : off)
        grid.late += o - typical > 0.5 * T;
    return grid;
}

StampGrid fit_stamp_grid_ns(const std::int64_t *t_ns, const std::uint64_t *seq, std::size_t n, std::size_t *fault_row)
{
    if (n == 0)
        return fit_stamp_grid(nullptr, seq, 0, fault_row);
    std::vector<double> t(n);
    for (std::size_t k = 0; k < n; ++k) {
        // The difference in unsigned 64 bits, exact for any two int64 stamps
        // (a signed difference can overflow), then its sign.
        const auto a = static_cast<std::uint64_t>(t_ns[k]), b = static_cast<std::uint64_t>(t_ns[0]);
        t[k] = (t_ns[k] >= t_ns[0] ? static_cast<double>(a - b) : -static_cast<double>(b - a)) * 1e-9;
    }
    return fit_stamp_grid(t.data(), seq, n, fault_row);
}

} // namespace gyrf::core
