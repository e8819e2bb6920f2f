#include "allan/all_tau.hpp"

#include "util/autocorrelation.hpp"
#include "util/default_init.hpp"
#include "util/hot_loops.hpp"
#include "util/huge_pages.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <exception>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>

namespace gyrf::core {

namespace {

using Fft = Eigen::FFT<double>;
using Complex = std::complex<double>;
using Long = long double;
constexpr double kEps = std::numeric_limits<double>::epsilon();

UninitDoubles huge_doubles(std::size_t n)
{
    UninitDoubles v;
    reserve_huge(v, n);
    v.resize(n);
    return v;
}

Fft half_spectrum_fft()
{
    Fft f;
    f.SetFlag(Fft::HalfSpectrum);
    return f;
}

// out[m] = sum_{s < m} z[s] z[s + m] for m < len (len a power of two), by
// halves: the factors of the upper half see every s of the lower half (one
// cross-correlation of length 2 len by FFT), and the rest is the same problem
// twice at half the size: a node (a, b, o) of size n adds
// sum_{s < j} z[a + s] z[b + s + j] to out[o + j], j < n. Taken level by
// level, so that every transform of a level has one size (Eigen's buffers
// and plan stay as they are; depth first, their resizing and zero-filling
// cost as much as the transforms). O(len log^2 len).
GYRF_HOT_CLONES
void end_cross_sums(const double *z, std::size_t len, double *out)
{
    constexpr std::size_t kDirect = 128; // below it the O(n^2) sums are cheaper
    struct Node {
        std::size_t a, b, o;
    };
    std::fill(out, out + len, 0.0);
    std::vector<Node> level{{0, 0, 0}}, next;
    Fft fft = half_spectrum_fft();
    // Working buffers for the largest level, on huge pages (fresh 4 KiB pages
    // cost about 2 ms a MB here): two signals and two half spectra.
    UninitDoubles work = huge_doubles(4 * len + 4);
    double *block = work.data(), *segment = block + len;
    auto *block_spectrum = reinterpret_cast<Complex *>(segment + len);
    auto *segment_spectrum = block_spectrum + (len / 2 + 1);
    std::size_t n = len;
    for (; n > kDirect; n /= 2) {
        // Lags h + j, j < h: sum_{s < h} z[a + s] z[b + h + s + j], a circular
        // correlation of size 2h with no wrap (s + j < 2h).
        const std::size_t h = n / 2, P = 2 * h;
        const auto nfft = static_cast<Eigen::Index>(P);
        std::fill(block + h, block + P, 0.0); // the block's upper half stays zero
        next.clear();
        for (const Node &node : level) {
            std::copy_n(z + node.a, h, block);
            std::copy_n(z + node.b + h, P, segment);
            fft.fwd(block_spectrum, block, nfft);
            fft.fwd(segment_spectrum, segment, nfft);
            for (std::size_t k = 0; k <= P / 2; ++k)
                segment_spectrum[k] *= std::conj(block_spectrum[k]);
            fft.inv(segment, segment_spectrum, nfft);
            double *o = out + node.o + h;
            for (std::size_t j = 0; j < h; ++j)
                o[j] += segment[j];
            next.push_back({node.a, node.b, node.o});
            next.push_back({node.a + h, node.b + 2 * h, node.o + h});
        }
        level.swap(next);
    }
    for (const Node &node : level) {
        const double *za = z + node.a;
        for (std::size_t j = 1; j < n; ++j) {
            const double *zb = z + node.b + j;
            double s = 0.0;
#pragma omp simd reduction(+ : s)
            for (std::size_t i = 0; i < j; ++i)
                s += za[i] * zb[i];
            out[node.o + j] += s;
        }
    }
}

// The running sum z_t (z_0 = 0, t = 0 .. 2 len) of one end's increments: the
// record's first ones, or its last ones reversed (zero past the record).
UninitDoubles end_running_sum(const double *u, std::size_t L, std::size_t len, bool from_end)
{
    UninitDoubles z = huge_doubles(2 * len + 1);
    std::fill(z.begin(), z.end(), 0.0);
    Long run = 0.0L;
    for (std::size_t k = 0; k < std::min(L, 2 * len); ++k) {
        run += from_end ? u[L - 1 - k] : u[k];
        z[k + 1] = static_cast<double>(run);
    }
    return z;
}

} // namespace

AllTauSums oadev_sums_all(const AngleSeries &x, std::size_t M, const SideWork &side)
{
    const std::size_t N = x.size();
    AllTauSums r;
    r.sum.assign(M + 1, 0.0);
    r.rel_error.assign(M + 1, std::numeric_limits<double>::infinity());
    if (M == 0 || N < 2 * M + 1) {
        for (std::size_t k = 0; k < side.count; ++k)
            side.run(k);
        return r;
    }
    const std::size_t L = N - 1;
    // Increments, then a least-squares line a + b (k - c) removed (any line
    // would do: the ramp's share is put back exactly below; this one makes
    // the products smallest), written straight into the autocorrelation's
    // transform buffer. zL: the detrended increments' sum.
    const std::size_t P = autocorrelation_size(L, 2 * M);
    UninitDoubles buffer = huge_doubles(P);
    double *u = buffer.data();
    double su = 0.0, sku = 0.0;
    const double c = static_cast<double>(L - 1) / 2.0;
    for (std::size_t k = 0; k < L; ++k) {
        const double d = x[k + 1] - x[k];
        u[k] = d;
        su += d;
        sku += (static_cast<double>(k) - c) * d;
    }
    const double Ld = static_cast<double>(L);
    const double a = su / Ld;
    const double b = L > 1 ? sku / (Ld * (Ld * Ld - 1.0) / 12.0) : 0.0; // sum (k - c)^2 = L (L^2 - 1) / 12
    Long zL = 0.0L;
    for (std::size_t k = 0; k < L; ++k) {
        u[k] = u[k] - a - b * (static_cast<double>(k) - c);
        zL += u[k];
    }
    std::fill(u + L, u + P, 0.0);
    // The ends' running sums before the transform overwrites the increments.
    std::size_t len = 1;
    while (len < M + 1)
        len *= 2;
    const UninitDoubles zh = end_running_sum(u, L, len, false), zt = end_running_sum(u, L, len, true);

    // Three tasks, the autocorrelation and the two ends' cross sums, on this
    // thread and one more, each taking the next one not yet taken (the
    // results do not depend on which thread computes them).
    UninitDoubles R = huge_doubles(2 * M), cross_h = huge_doubles(len), cross_t = huge_doubles(len);
    std::exception_ptr errors[4];
    std::mutex side_error_lock;
    std::atomic<int> next{0};
    std::atomic<std::size_t> next_side{0};
    auto take = [&] {
        for (int task; (task = next.fetch_add(1)) < 3;) {
            try {
                if (task == 0)
                    autocorrelation_in_place(buffer.data(), P, L, 2 * M, R.data());
                else if (task == 1)
                    end_cross_sums(zh.data(), len, cross_h.data());
                else
                    end_cross_sums(zt.data(), len, cross_t.data());
            } catch (...) {
                errors[task] = std::current_exception();
            }
        }
        // Then the caller's side work, shared the same way (the thread that
        // finishes its task first starts on it).
        try {
            for (std::size_t k; (k = next_side.fetch_add(1)) < side.count;)
                side.run(k);
        } catch (...) {
            next_side = side.count; // stop both
            const std::lock_guard<std::mutex> hold(side_error_lock);
            if (!errors[3])
                errors[3] = std::current_exception();
        }
    };
    std::thread worker;
    try {
        worker = std::thread(take);
    } catch (const std::system_error &) {
        // no thread: this one takes all three
    }
    take();
    if (worker.joinable())
        worker.join();
    for (const std::exception_ptr &e : errors)
        if (e)
            std::rethrow_exception(e);
    buffer = UninitDoubles();

    // Each end's partial terms (the squares of the second differences that
    // overlap it, the angle held at its end value beyond):
    // E(m) = sum_{t=1}^{2m-1} z_t^2 + 4 sum_{s=1}^{m-1} z_s^2 - 4 sum_{s=1}^{m-1} z_s z_{s+m},
    // the squares as running sums (long double) read at 2m - 1 and m - 1.
    // The full correlation with the kernel h = (-1 x m, +1 x m):
    // F(m) = sum_k w_m(k) R(|k|), w_m(k) = 2m - 3|k| (|k| <= m), |k| - 2m
    // (m <= |k| < 2m), from the prefix sums P0(K) of R(k) and P1(K) of k R(k),
    // k = 1..K, read at K = m and K = 2m - 1: running sums, no arrays.
    //
    // The ramp's share: d_i = d'_i + b m^2, so S = S' + 2 b m^2 sum_i d'_i +
    // (N - 2m) b^2 m^4, where sum_i d'_i telescopes to the running sums of the
    // detrended angle z at both ends: sum_{i<K} (z_{i+2m} - 2 z_{i+m} + z_i),
    // K = N - 2m, = [Z(N) - Z(2m)] - 2 [Z(N-m) - Z(m)] + Z(N-2m), Z(t) the sum
    // of z_s for s < t; near the end z_{L-t} = z_L - tz_t, tz the tail's
    // running sum (z_L, the detrended increments' sum, is zero but for rounding).
    const double R0 = R[0];
    Long p0_m = 0.0L, p1_m = 0.0L, p0_2m = 0.0L, p1_2m = 0.0L; // P0, P1 at m and at 2m - 1
    Long zh_m = 0.0L, zh_2m = 0.0L, zt_m = 0.0L, zt_2m = 0.0L; // Z(m), Z(2m); sum_{t<m} tz_t, sum_{t<2m} tz_t
    Long qh_odd = 0.0L, qh_half = 0.0L, qt_odd = 0.0L, qt_half = 0.0L; // the squares at 2m - 1 and m - 1
    for (std::size_t m = 1; m <= M; ++m) {
        const Long ml = static_cast<Long>(m);
        p0_m += R[m];
        p1_m += ml * R[m];
        for (std::size_t k = m == 1 ? 1 : 2 * m - 2; k <= 2 * m - 1; ++k) {
            p0_2m += R[k];
            p1_2m += static_cast<Long>(k) * R[k];
        }
        zh_m += zh[m - 1];
        zt_m += zt[m - 1];
        for (std::size_t t = 2 * m - 2; t < 2 * m; ++t) {
            zh_2m += zh[t];
            zt_2m += zt[t];
        }
        for (std::size_t t = m == 1 ? 1 : 2 * m - 2; t <= 2 * m - 1; ++t) {
            qh_odd += static_cast<Long>(zh[t]) * zh[t];
            qt_odd += static_cast<Long>(zt[t]) * zt[t];
        }
        if (m >= 2) {
            qh_half += static_cast<Long>(zh[m - 1]) * zh[m - 1];
            qt_half += static_cast<Long>(zt[m - 1]) * zt[m - 1];
        }
        const Long mag_h = qh_odd + 4.0L * qh_half, mag_t = qt_odd + 4.0L * qt_half;
        const Long e_h = mag_h - 4.0L * static_cast<Long>(cross_h[m]), e_t = mag_t - 4.0L * static_cast<Long>(cross_t[m]);
        const Long F = 2.0L * ml * R0 + 2.0L * (2.0L * ml * p0_m - 3.0L * p1_m + (p1_2m - p1_m) - 2.0L * ml * (p0_2m - p0_m));
        const Long s_detrended = F - e_h - e_t;
        // T(j) = Z(N) - Z(N-j), the last j values of z: z_{L-t} = zL - tz_t.
        const Long t_m = ml * zL - zt_m, t_2m = 2.0L * ml * zL - zt_2m;
        const Long telescoped = -zh_2m + 2.0L * zh_m + 2.0L * t_m - t_2m;
        const Long m2 = ml * ml;
        const Long K = static_cast<Long>(N - 2 * m);
        const Long s = s_detrended + 2.0L * b * m2 * telescoped + K * b * b * m2 * m2;
        // Error: the transform's about eps R(0) per lag, summed over the
        // kernel's 4m - 1 lags as independent errors (sqrt of the sum of w^2);
        // the ends' cross sums about eps times what they sum, per halving; the
        // combination's own rounding.
        const double md = static_cast<double>(m);
        const double w2 = 4.0 * md * md + 2.0 * (4.0 * md * md * md - 6.0 * md * md * (md + 1.0) +
                                                 1.5 * md * (md + 1.0) * (2.0 * md + 1.0) +
                                                 (md - 1.0) * md * (2.0 * md - 1.0) / 6.0);
        const double levels = std::log2(2.0 * md + 2.0) + 1.0;
        const double err = kEps * (8.0 * R0 * std::sqrt(std::max(w2, 1.0)) * std::sqrt(std::log2(static_cast<double>(N))) +
                                   4.0 * levels * static_cast<double>(mag_h + mag_t) +
                                   4.0 * static_cast<double>(std::abs(F) + std::abs(e_h) + std::abs(e_t)));
        r.sum[m] = static_cast<double>(s);
        // (16 eps: the floor of any sum's own rounding)
        r.rel_error[m] = s > 0.0L ? err / static_cast<double>(s) + 16.0 * kEps : std::numeric_limits<double>::infinity();
    }
    return r;
}

} // namespace gyrf::core
