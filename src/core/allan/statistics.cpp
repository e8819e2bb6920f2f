#include "allan/statistics.hpp"

#include <array>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>

#include "allan/octave_chain.hpp"
#include "util/hot_loops.hpp"
#include "util/name_table.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <set>

namespace gyrf::core {

namespace {
// fn(0, half) and fn(half, n), the second on a thread of its own where one
// starts (else after the first, here); an exception in either is rethrown.
template <class Fn>
void in_two_halves(std::size_t half, std::size_t n, Fn fn)
{
    std::exception_ptr failed;
    std::thread second;
    try {
        second = std::thread([&] {
            try {
                fn(half, n);
            } catch (...) {
                failed = std::current_exception();
            }
        });
    } catch (const std::system_error &) {
        fn(0, half);
        fn(half, n);
        return;
    }
    try {
        fn(0, half);
    } catch (...) {
        second.join();
        throw;
    }
    second.join();
    if (failed)
        std::rethrow_exception(failed);
}

// Prefix sum of (y_i - mean) tau0 over [b, e) into out[b..e), starting from
// `start`, in blocks: within a block plain running sums (short chains,
// little rounding), each block started from an offset kept in
// Neumaier-compensated form, so the rounding does not grow with n. The
// stored x_k still carries one rounding of its own, eps |x_k|, and one of its
// place in the block. A block runs as four quarters at once (four
// independent chains of additions: one serial chain was 12 % of a 1e7
// analysis, waiting on each addition's latency), each quarter then moved by
// the sum of the quarters before it.
constexpr std::size_t kPrefixLanes = 4, kPrefixQuarter = 64, kPrefixBlock = kPrefixLanes * kPrefixQuarter;

void compensated_prefix(const double *y, std::size_t b0, std::size_t e0, double mean, double tau0, double start_at,
                        double *out)
{
    double offset = start_at, comp = 0.0;
    for (std::size_t b = b0; b < e0; b += kPrefixBlock) {
        const std::size_t e = std::min(e0, b + kPrefixBlock);
        const double start = offset + comp;
        double local = 0.0;
        if (e - b == kPrefixBlock) {
            double acc[kPrefixLanes] = {0.0, 0.0, 0.0, 0.0};
            for (std::size_t j = 0; j < kPrefixQuarter; ++j)
                for (std::size_t c = 0; c < kPrefixLanes; ++c) {
                    acc[c] += (y[b + c * kPrefixQuarter + j] - mean) * tau0;
                    out[b + c * kPrefixQuarter + j] = acc[c];
                }
            for (std::size_t c = 0; c < kPrefixLanes; ++c) {
                double *q = out + b + c * kPrefixQuarter;
                for (std::size_t j = 0; j < kPrefixQuarter; ++j)
                    q[j] = start + (local + q[j]);
                local += acc[c];
            }
        } else {
            for (std::size_t i = b; i < e; ++i) {
                local += (y[i] - mean) * tau0;
                out[i] = start + local;
            }
        }
        const double t = offset + local;
        if (std::abs(offset) >= std::abs(local))
            comp += (offset - t) + local;
        else
            comp += (local - t) + offset;
        offset = t;
    }
}
} // namespace

void rate_to_angle(const double *y, std::size_t n, double tau0, AngleSeries &x)
{
    // A record of 2^20 samples or more runs as two halves (on two threads
    // where a second starts): three passes over 8 MB or more each, bound by
    // memory, a fifth of a 1e7 analysis in one thread. The split depends on
    // n alone, so the angles do not depend on the threads.
    constexpr std::size_t kSplitAt = std::size_t{1} << 20;
    const std::size_t half = n >= kSplitAt ? (n / 2) / kPrefixBlock * kPrefixBlock : n;
    auto sum_of = [&](std::size_t b, std::size_t e, double shift) {
        const Eigen::Map<const Eigen::ArrayXd> ya(y + b, static_cast<Eigen::Index>(e - b));
        return (ya - shift).sum();
    };
    double sums[2] = {0.0, 0.0};
    auto each_half = [&](auto fn) {
        if (half == n)
            fn(0, n);
        else
            in_two_halves(half, n, fn);
    };
    each_half([&](std::size_t b, std::size_t e) { sums[b == 0 ? 0 : 1] = sum_of(b, e, 0.0); });
    const double first_mean = (sums[0] + sums[1]) / static_cast<double>(n);
    // Second pass: the mean of the residuals, so a large bias leaves nothing behind.
    each_half([&](std::size_t b, std::size_t e) { sums[b == 0 ? 0 : 1] = sum_of(b, e, first_mean); });
    const double shift = (sums[0] + sums[1]) / static_cast<double>(n);
    const double mean = first_mean + shift;
    // The second half starts where the first ends: sum_{i < half} (y_i - mean) tau0.
    const double second_start = (sums[0] - static_cast<double>(half) * shift) * tau0;
    x.resize(n + 1);
    x[0] = 0.0;
    each_half([&](std::size_t b, std::size_t e) {
        compensated_prefix(y, b, e, mean, tau0, b == 0 ? 0.0 : second_start, x.data() + 1);
    });
}

namespace {

using Strided = Eigen::Map<const Eigen::ArrayXd, 0, Eigen::InnerStride<>>;

// Sums of squared second (third) differences x_{i+2m} - 2 x_{i+m} + x_i over
// i = 0, s, 2s, ... (count terms): contiguous ones as hot loops (see
// util/hot_loops.hpp), strided ones through Eigen maps; the second
// differences' contiguous sums are second_sums_chain's below.
GYRF_HOT_CLONES
double sum_sq_third_contiguous(const double *x, std::size_t m, std::size_t count)
{
    double s = 0.0;
#pragma omp simd reduction(+ : s)
    for (std::size_t i = 0; i < count; ++i) {
        const double d = x[i + 3 * m] - 3.0 * x[i + 2 * m] + 3.0 * x[i + m] - x[i];
        s += d * d;
    }
    return s;
}

// OADEV sums of the octave chains (allan/octave_chain.hpp), in blocks of
// kChainBlock terms whose sums are added in order: a factor's sum rounds the
// same in a chain as alone (allan-threads checks an octave analysis against
// each factor alone, bit for bit).
constexpr std::size_t kChainBlock = 4096;

// Adds to s[0..K) the terms of the chain m[0..K) at i in [b, b + n).
void chain_block(std::size_t K, const double *x, const std::size_t *m, std::size_t b, std::size_t n, double *s)
{
    const double *q[kMaxChain + 2];
    q[0] = x + b;
    for (std::size_t k = 0; k < K; ++k)
        q[k + 1] = x + b + m[k];
    q[K + 1] = x + b + 2 * m[K - 1];
    chain_sums(K, q, n, s);
}

// s[k] = sum over i < N - 2 m[k] of (x_{i+2m_k} - 2 x_{i+m_k} + x_i)^2 for a
// chain m[0..K) (K <= kMaxChain, m[k+1] = 2 m[k]) over N angles.
void second_sums_chain(const double *x, std::size_t N, const std::size_t *m, std::size_t K, double *s)
{
    std::size_t count[kMaxChain];
    for (std::size_t k = 0; k < K; ++k) {
        count[k] = N - 2 * m[k];
        s[k] = 0.0;
    }
    // Counts fall along the chain: the first `active` factors have terms at
    // b, the first `full` a whole block of them; the others end in it.
    std::size_t active = K;
    for (std::size_t b = 0; active > 0; b += kChainBlock) {
        while (active > 0 && count[active - 1] <= b)
            --active;
        std::size_t full = active;
        while (full > 0 && count[full - 1] < b + kChainBlock)
            --full;
        if (full > 0) {
            double part[kMaxChain] = {};
            chain_block(full, x, m, b, kChainBlock, part);
            for (std::size_t k = 0; k < full; ++k)
                s[k] += part[k];
        }
        for (std::size_t k = full; k < active; ++k) {
            double part = 0.0;
            chain_block(1, x, m + k, b, count[k] - b, &part);
            s[k] += part;
        }
    }
}

// One factor: a chain of one (the same sum, bit for bit, as in any chain).
double sum_sq_second_lanes(const double *x, std::size_t N, std::size_t m)
{
    double s = 0.0;
    second_sums_chain(x, N, &m, 1, &s);
    return s;
}

// Sum of squared differences of order 2 or 3 at factor m over i = 0, s, 2s,
// ... (count terms): the contiguous ones as the hot loops above, strided
// ones through Eigen maps.
double sum_sq_difference(int order, const double *x, std::size_t m, std::size_t stride, std::size_t count)
{
    if (stride == 1)
        return order == 2 ? sum_sq_second_lanes(x, count + 2 * m, m) : sum_sq_third_contiguous(x, m, count);
    const auto n = static_cast<Eigen::Index>(count);
    const Eigen::InnerStride<> st(static_cast<Eigen::Index>(stride));
    const Strided a(x + order * m, n, st), b(x + (order - 1) * m, n, st), c(x + (order - 2) * m, n, st);
    if (order == 2)
        return (a - 2.0 * b + c).square().sum();
    const Strided d(x, n, st);
    return (a - 3.0 * b + 3.0 * c - d).square().sum();
}

// Eight sums at once: s[j] = sum_{i < count} (x_{i+2(m+j)} - 2 x_{i+m+j} + x_i)^2.
GYRF_HOT_CLONES
void sum_sq_second_8(const double *x, std::size_t m, std::size_t count, double *s)
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
    const double *a = x + m, *b = x + 2 * m;
#pragma omp simd reduction(+ : s0, s1, s2, s3, s4, s5, s6, s7)
    for (std::size_t i = 0; i < count; ++i) {
        const double xi = x[i];
        const double d0 = b[i] - 2.0 * a[i] + xi, d1 = b[i + 2] - 2.0 * a[i + 1] + xi;
        const double d2 = b[i + 4] - 2.0 * a[i + 2] + xi, d3 = b[i + 6] - 2.0 * a[i + 3] + xi;
        const double d4 = b[i + 8] - 2.0 * a[i + 4] + xi, d5 = b[i + 10] - 2.0 * a[i + 5] + xi;
        const double d6 = b[i + 12] - 2.0 * a[i + 6] + xi, d7 = b[i + 14] - 2.0 * a[i + 7] + xi;
        s0 += d0 * d0;
        s1 += d1 * d1;
        s2 += d2 * d2;
        s3 += d3 * d3;
        s4 += d4 * d4;
        s5 += d5 * d5;
        s6 += d6 * d6;
        s7 += d7 * d7;
    }
    s[0] = s0, s[1] = s1, s[2] = s2, s[3] = s3, s[4] = s4, s[5] = s5, s[6] = s6, s[7] = s7;
}

} // namespace

namespace {
// One deviation item or one item of the side work.
struct Task {
    bool side;
    std::size_t index;
};

// The deviation items (in decreasing cost) and the side work's (in the order
// given, also decreasing for the analysis's noise identifications) taken
// alternately, so that the two kinds share the threads from the start.
std::vector<Task> merged_tasks(std::size_t deviation_items, std::size_t side_items)
{
    std::vector<Task> tasks;
    tasks.reserve(deviation_items + side_items);
    for (std::size_t i = 0; i < std::max(deviation_items, side_items); ++i) {
        if (i < deviation_items)
            tasks.push_back({false, i});
        if (i < side_items)
            tasks.push_back({true, i});
    }
    return tasks;
}

// Runs deviation(i) and side.run(k) for every task, on `threads` threads
// that each take the next task not yet taken (items of very different
// cost: a factor-1 pass over 1e7 angles against a factor-2^20 one); in this
// thread alone when threads <= 1 or there are fewer than two tasks. Each task
// writes only its own results, so which thread ran it changes nothing. A
// worker thread that cannot start leaves its tasks to the others; an
// exception in any task is rethrown here (the first one; the other threads
// stop taking tasks).
template <class Deviation>
void run_tasks(unsigned threads, std::size_t deviation_items, const SideWork &side, Deviation deviation)
{
    const std::vector<Task> tasks = merged_tasks(deviation_items, side.count);
    auto run_one = [&](const Task &t) {
        if (t.side)
            side.run(t.index);
        else
            deviation(t.index);
    };
    if (threads <= 1 || tasks.size() < 2) {
        for (const Task &t : tasks)
            run_one(t);
        return;
    }
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::exception_ptr failed;
    std::mutex failed_lock;
    auto worker = [&]() {
        for (std::size_t k; !stop.load(std::memory_order_relaxed) &&
                            (k = next.fetch_add(1, std::memory_order_relaxed)) < tasks.size();) {
            try {
                run_one(tasks[k]);
            } catch (...) {
                const std::lock_guard<std::mutex> hold(failed_lock);
                if (!failed)
                    failed = std::current_exception();
                stop = true;
            }
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) {
        try {
            pool.emplace_back(worker);
        } catch (const std::system_error &) {
            break; // fewer helpers: the tasks are shared among those that started
        }
    }
    worker();
    for (auto &th : pool)
        th.join();
    if (failed)
        std::rethrow_exception(failed);
}
} // namespace

std::vector<DevPoint> oadev_many(const AngleSeries &xv, const std::vector<std::size_t> &factors, double tau0,
                                 unsigned threads, const SideWork &side)
{
    const double *x = xv.data();
    const std::size_t N = xv.size();
    std::vector<DevPoint> out(factors.size());
    // Work items: runs of eight consecutive factors (an all-tau set) and
    // chains of up to kMaxChain factors each twice the one before (the
    // octave taus; a factor in no such chain is a chain of one). The
    // costliest first: runs and chains in increasing m.
    struct Item {
        std::size_t first = 0, len = 1; // factors[first .. first + len)
        bool run = false;                // eight consecutive factors, else a chain
    };
    std::vector<Item> items;
    for (std::size_t i = 0; i < factors.size();) {
        bool run = i + 8 <= factors.size();
        for (std::size_t j = 1; run && j < 8; ++j)
            run = factors[i + j] == factors[i] + j;
        std::size_t len = run ? 8 : 1;
        while (!run && len < kMaxChain && i + len < factors.size() && factors[i + len] == 2 * factors[i + len - 1])
            ++len;
        items.push_back({i, len, run});
        i += len;
    }
    auto finish = [&](std::size_t idx, double s) {
        const std::size_t m = factors[idx], M = N - 2 * m;
        const double tau = static_cast<double>(m) * tau0;
        out[idx].count = static_cast<double>(M);
        out[idx].dev = std::sqrt(s / (2.0 * static_cast<double>(M) * tau * tau));
    };
    auto item = [&](std::size_t w) {
        const Item &it = items[w];
        const std::size_t i = it.first;
        const std::size_t m = factors[i];
        if (!it.run) {
            double sums[kMaxChain];
            second_sums_chain(x, N, factors.data() + i, it.len, sums);
            for (std::size_t j = 0; j < it.len; ++j)
                finish(i + j, sums[j]);
            return;
        }
        // The common terms (i < N - 2(m+7)), then each factor's own tail.
        const std::size_t common = N - 2 * (m + 7);
        double s[8];
        sum_sq_second_8(x, m, common, s);
        for (std::size_t j = 0; j < 8; ++j) {
            const std::size_t mj = m + j;
            for (std::size_t k = common; k < N - 2 * mj; ++k) {
                const double d = x[k + 2 * mj] - 2.0 * x[k + mj] + x[k];
                s[j] += d * d;
            }
            finish(i + j, s[j]);
        }
    };
    run_tasks(threads, items.size(), side, item);
    return out;
}

namespace {

// Allan (order 2) and Hadamard (order 3) variances: the mean square of the
// differences of order d at factor m, over every sample (overlapping) or at
// multiples of m, divided by 2 (AVAR) or 6 (HVAR) tau^2.
template <int kOrder, bool kOverlapping>
DevPoint difference_deviation(const AngleSeries &x, std::size_t m, double tau0)
{
    const std::size_t N = x.size();
    const std::size_t M = kOverlapping ? N - kOrder * m : (N - 1) / m - (kOrder - 1);
    const double tau = static_cast<double>(m) * tau0;
    const double s = sum_sq_difference(kOrder, x.data(), m, kOverlapping ? 1 : m, M);
    const double norm = kOrder == 2 ? 2.0 : 6.0;
    return {std::sqrt(s / (norm * static_cast<double>(M) * tau * tau)), static_cast<double>(M)};
}

// MDEV (and TDEV = tau/sqrt(3) MDEV, angle units): inner sums
// s_j = sum_{i=j}^{j+m-1} (x_{i+2m} - 2 x_{i+m} + x_i), slid along j in O(1)
// per step, recomputed from scratch at the start of every chunk of
// max(1024, m) steps so rounding cannot accumulate over long records. (A
// chunk of 1024 steps whatever m made the recomputations O(N m / 1024): 14 s
// for the octave taus of 1e7 samples. A slide of m steps adds rounding of the
// order of the recomputed sum's own.) The chunks are independent, so four
// are slid at once: one chain of dependent additions per chunk, four chains
// in flight.
template <bool kTime>
DevPoint modified_deviation(const AngleSeries &xv, std::size_t m, double tau0)
{
    const double *x = xv.data();
    const std::size_t N = xv.size();
    const double tau = static_cast<double>(m) * tau0;
    const std::size_t M = N - 3 * m + 1;
    auto second_diff = [&](std::size_t i) { return x[i + 2 * m] - 2.0 * x[i + m] + x[i]; };
    auto start_sum = [&](std::size_t j) {
        double s = 0.0;
        for (std::size_t i = j; i < j + m; ++i)
            s += second_diff(i);
        return s;
    };
    const std::size_t period = std::max<std::size_t>(1024, m);
    const std::size_t chunks = (M + period - 1) / period;
    double total = 0.0;
    std::size_t c = 0;
    // One step of the slide adds d_{j+m} - d_j, d the second difference:
    // the third difference x_{j+3m} - 3 x_{j+2m} + 3 x_{j+m} - x_j (four
    // loads, not six).
    auto slide = [&](std::size_t j) { return (x[j + 3 * m] - 3.0 * x[j + 2 * m]) + (3.0 * x[j + m] - x[j]); };
    for (; (c + 4) * period <= M; c += 4) {
        const std::size_t j0 = c * period, j1 = j0 + period, j2 = j1 + period, j3 = j2 + period;
        double s0 = start_sum(j0), s1 = start_sum(j1), s2 = start_sum(j2), s3 = start_sum(j3);
        double t0 = s0 * s0, t1 = s1 * s1, t2 = s2 * s2, t3 = s3 * s3;
        for (std::size_t k = 1; k < period; ++k) {
            s0 += slide(j0 + k - 1);
            s1 += slide(j1 + k - 1);
            s2 += slide(j2 + k - 1);
            s3 += slide(j3 + k - 1);
            t0 += s0 * s0;
            t1 += s1 * s1;
            t2 += s2 * s2;
            t3 += s3 * s3;
        }
        total += (t0 + t1) + (t2 + t3);
    }
    for (; c < chunks; ++c) { // the remaining chunks, the last one possibly short
        const std::size_t j0 = c * period, len = std::min(period, M - j0);
        double s = start_sum(j0), t = s * s;
        for (std::size_t k = 1; k < len; ++k) {
            s += slide(j0 + k - 1);
            t += s * s;
        }
        total += t;
    }
    const double md = static_cast<double>(m);
    const double dev = std::sqrt(total / (2.0 * md * md * tau * tau * static_cast<double>(M)));
    return {kTime ? dev * tau / std::sqrt(3.0) : dev, static_cast<double>(M)};
}

// TOTDEV, SP 1065 eq. (25): the series reflected about both ends,
// x*_{-j} = 2 x_0 - x_j and x*_{N-1+j} = 2 x_{N-1} - x_{N-1-j}, and the
// second differences summed at i = 1..N-2.
DevPoint total_deviation(const AngleSeries &xv, std::size_t m, double tau0)
{
    const double *x = xv.data();
    const std::size_t N = xv.size();
    const double tau = static_cast<double>(m) * tau0;
    auto ext = [&](long k) {
        const long last = static_cast<long>(N) - 1;
        if (k < 0)
            return 2.0 * x[0] - x[-k];
        if (k > last)
            return 2.0 * x[last] - x[2 * last - k];
        return x[k];
    };
    const long lm = static_cast<long>(m);
    double s = 0.0;
    for (long i = 1; i + 1 < static_cast<long>(N); ++i) {
        const double d = ext(i - lm) - 2.0 * x[i] + ext(i + lm);
        s += d * d;
    }
    return {std::sqrt(s / (2.0 * tau * tau * static_cast<double>(N - 2))), static_cast<double>(N - 2)};
}

// MTOTDEV (NIST SP 1065 section 5.2.12; Howe & Vernotte 1999), without bias
// correction: each of the N - 3m + 1 subsequences of 3m points loses its
// linear trend (the difference of the means of its first and last
// floor(3m/2) points over their distance, 3m - floor(3m/2): an odd length
// leaves the middle point out), is extended to 9m points by even
// (uninverted) reflection at both ends, and contributes the mean of the 6m
// squared inner sums of m second differences there, as in MVAR. O(9m) per
// subsequence: O(N m) per tau, with one 9m-point workspace.
DevPoint modified_total_deviation(const AngleSeries &xv, std::size_t m, double tau0)
{
    const std::size_t N = xv.size(), len = 3 * m, M = N - len + 1, half = len / 2;
    const double tau = static_cast<double>(m) * tau0;
    std::vector<double> ext(9 * m);
    double total = 0.0;
    for (std::size_t n = 0; n < M; ++n) {
        const double *s = xv.data() + n;
        double first = 0.0, last = 0.0;
        for (std::size_t k = 0; k < half; ++k) {
            first += s[k];
            last += s[len - half + k];
        }
        const double slope = (last - first) / static_cast<double>(half) / static_cast<double>(len - half);
        for (std::size_t k = 0; k < len; ++k) {
            const double d = s[k] - slope * static_cast<double>(k);
            ext[len - 1 - k] = d;     // reflected before
            ext[len + k] = d;         // itself
            ext[3 * len - 1 - k] = d; // reflected after
        }
        auto second_diff = [&](std::size_t i) { return ext[i + 2 * m] - 2.0 * ext[i + m] + ext[i]; };
        double inner = 0.0, sum = 0.0;
        for (std::size_t i = 0; i < m; ++i)
            inner += second_diff(i);
        for (std::size_t j = 0; j < 6 * m; ++j) {
            if (j > 0)
                inner += second_diff(j + m - 1) - second_diff(j - 1);
            sum += inner * inner;
        }
        total += sum / (6.0 * static_cast<double>(m));
    }
    const double md = static_cast<double>(m);
    return {std::sqrt(total / (2.0 * md * md * tau * tau * static_cast<double>(M))), static_cast<double>(M)};
}

// Largest factors: second differences need N - 2m >= 1 (ADEV: floor((N-1)/m)
// >= 2; TOTDEV as Stable32, tau <= T/2), modified ones N - 3m + 1 >= 1, third
// differences N - 3m >= 1 (HDEV: floor((N-1)/m) >= 3).
std::size_t half_record(std::size_t N) { return (N - 1) / 2; }
std::size_t third_record(std::size_t N) { return N / 3; }
std::size_t hadamard_record(std::size_t N) { return N >= 4 ? (N - 1) / 3 : 0; }

constexpr EdfRule greenhall(bool overlapping, bool modified = false)
{
    return EdfRule{true, overlapping, modified, {}};
}

// SP 1065 Table 7 (TOTDEV, FM noise only) and Table 8 (MTOTDEV): b, c of
// edf = b N/m - c for alpha = 2, 1, 0, -1, -2.
constexpr EdfRule kTotalEdf{false, true, false, {{0, 0}, {0, 0}, {1.50, 0.0}, {1.17, 0.22}, {0.93, 0.36}}};
constexpr EdfRule kModTotalEdf{false, true, true, {{1.90, 2.1}, {1.20, 1.40}, {1.10, 1.2}, {0.85, 0.50}, {0.75, 0.31}}};

constexpr unsigned kAllTerms = 0x1f;

constexpr AllanStatInfo kStats[] = {
    {AllanStat::oadev, "oadev", "overlapping Allan deviation", 2, half_record, difference_deviation<2, true>,
     greenhall(true), TermFamily::allan},
    {AllanStat::adev, "adev", "non-overlapping Allan deviation", 2, half_record, difference_deviation<2, false>,
     greenhall(false), TermFamily::allan},
    {AllanStat::mdev, "mdev", "modified Allan deviation", 2, third_record, modified_deviation<false>,
     greenhall(true, true), TermFamily::modified},
    {AllanStat::hdev, "hdev", "non-overlapping Hadamard deviation", 3, hadamard_record,
     difference_deviation<3, false>, greenhall(false), TermFamily::hadamard},
    {AllanStat::ohdev, "ohdev", "overlapping Hadamard deviation", 3, hadamard_record, difference_deviation<3, true>,
     greenhall(true), TermFamily::hadamard},
    {AllanStat::tdev, "tdev", "time deviation, tau/sqrt(3) MDEV (angle units)", 2, third_record,
     modified_deviation<true>, greenhall(true, true), TermFamily::time},
    {AllanStat::totdev, "totdev", "total deviation (doubly reflected series)", 2, half_record, total_deviation,
     kTotalEdf, TermFamily::total},
    // Without bias correction MTOT is not MVAR even for white FM (ADEV /
    // sqrt(2) at m = 1, about 0.87 MDEV at m = 128 on the bundled recording),
    // so no noise term is read from it.
    {AllanStat::mtotdev, "mtotdev", "modified total deviation (no bias correction; O(N m) per tau)", 2,
     third_record, modified_total_deviation, kModTotalEdf, TermFamily::modified, kAllTerms},
};
static_assert(rows_in_value_order(kStats, [](const AllanStatInfo &r) { return r.stat; }),
              "kStats: row i must hold the statistic of value i");

} // namespace

const AllanStatInfo *find_allan_stat(int stat)
{
    return row_of_value(kStats, stat);
}

const AllanStatInfo *find_allan_stat(const char *name)
{
    return row_of_name(kStats, name);
}

const AllanStatInfo &allan_stat_info(AllanStat stat)
{
    return kStats[static_cast<int>(stat)];
}

std::size_t max_averaging_factor(AllanStat stat, std::size_t N)
{
    return N < 3 ? 0 : allan_stat_info(stat).max_factor(N);
}

DevPoint allan_deviation(AllanStat stat, const AngleSeries &x, std::size_t m, double tau0)
{
    return allan_stat_info(stat).deviation(x, m, tau0);
}

std::vector<DevPoint> deviations_many(AllanStat stat, const AngleSeries &x,
                                      const std::vector<std::size_t> &factors, double tau0, unsigned threads,
                                      const SideWork &side)
{
    std::vector<DevPoint> out(factors.size());
    // Tasks in the factors' order: the cost of a factor falls with m for most
    // statistics (rises for MTOTDEV, whose last factors then finish late).
    run_tasks(threads, factors.size(), side, [&](std::size_t i) { out[i] = allan_deviation(stat, x, factors[i], tau0); });
    return out;
}

std::vector<std::size_t> averaging_factors(int kind, std::size_t max_m, int per_decade)
{
    std::vector<std::size_t> out;
    if (max_m == 0)
        return out;
    switch (kind) {
    case 0:
        for (std::size_t m = 1; m <= max_m; m *= 2)
            out.push_back(m);
        break;
    case 1:
        for (std::size_t dec = 1; dec <= max_m; dec *= 10)
            for (std::size_t f : {1, 2, 4})
                if (f * dec <= max_m)
                    out.push_back(f * dec);
        break;
    case 2:
        for (std::size_t m = 1; m <= max_m; ++m)
            out.push_back(m);
        break;
    case 3: {
        std::set<std::size_t> s;
        const double steps = std::log10(static_cast<double>(max_m)) * per_decade;
        for (int k = 0; k <= static_cast<int>(std::floor(steps + 1e-9)); ++k) {
            const auto m = static_cast<std::size_t>(std::llround(std::pow(10.0, static_cast<double>(k) / per_decade)));
            if (m >= 1 && m <= max_m)
                s.insert(m);
        }
        out.assign(s.begin(), s.end());
        break;
    }
    default: break;
    }
    return out;
}

} // namespace gyrf::core
