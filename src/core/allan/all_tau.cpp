#include "allan/all_tau.hpp"

#include "util/autocorrelation.hpp"
#include "util/default_init.hpp"
#include "util/hot_loops.hpp"
#include "util/huge_pages.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <exception>
#include <limits>
#include <atomic>
#include <system_error>
#include <thread>

namespace gyrf::core {

namespace {

using Fft = Eigen::FFT<double>;
using Complex = std::complex<double>;
using Long = long double;
constexpr double kEps = std::numeric_limits<double>::epsilon();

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
void end_cross_sums(const std::vector<double> &z, std::size_t len, std::vector<double> &out)
{
    constexpr std::size_t kDirect = 128; // below it the O(n^2) sums are cheaper
    struct Node {
        std::size_t a, b, o;
    };
    out.assign(len, 0.0);
    std::vector<Node> level{{0, 0, 0}}, next;
    Fft fft = half_spectrum_fft();
    std::vector<double> block, segment;
    std::vector<Complex> block_spectrum, segment_spectrum;
    std::size_t n = len;
    for (; n > kDirect; n /= 2) {
        // Lags h + j, j < h: sum_{s < h} z[a + s] z[b + h + s + j], a circular
        // correlation of size 2h with no wrap (s + j < 2h).
        const std::size_t h = n / 2, P = 2 * h;
        const auto nfft = static_cast<Eigen::Index>(P);
        block.assign(P, 0.0); // its upper half stays zero
        segment.resize(P);
        block_spectrum.resize(P / 2 + 1);
        segment_spectrum.resize(P / 2 + 1);
        next.clear();
        for (const Node &node : level) {
            std::copy_n(z.data() + node.a, h, block.data());
            std::copy_n(z.data() + node.b + h, P, segment.data());
            fft.fwd(block_spectrum.data(), block.data(), nfft);
            fft.fwd(segment_spectrum.data(), segment.data(), nfft);
            for (std::size_t k = 0; k < segment_spectrum.size(); ++k)
                segment_spectrum[k] *= std::conj(block_spectrum[k]);
            fft.inv(segment.data(), segment_spectrum.data(), nfft);
            double *o = out.data() + node.o + h;
            for (std::size_t j = 0; j < h; ++j)
                o[j] += segment[j];
            next.push_back({node.a, node.b, node.o});
            next.push_back({node.a + h, node.b + 2 * h, node.o + h});
        }
        level.swap(next);
    }
    for (const Node &node : level) {
        const double *za = z.data() + node.a;
        for (std::size_t j = 1; j < n; ++j) {
            const double *zb = z.data() + node.b + j;
            double s = 0.0;
#pragma omp simd reduction(+ : s)
            for (std::size_t i = 0; i < j; ++i)
                s += za[i] * zb[i];
            out[node.o + j] += s;
        }
    }
}

// The partial terms of one end of the record: for the increments v (the
// record's first, or its last ones reversed) and their running sum z
// (z_0 = 0), E(m) = sum_{t=1}^{2m-1} z_t^2 + 4 sum_{s=1}^{m-1} z_s^2
// - 4 sum_{s=1}^{m-1} z_s z_{s+m}: the squares of the second differences that
// overlap the record's end (the angle held at its end value beyond it).
// Also the size of what was summed (for the error estimate).
struct EndTerms {
    std::vector<double> e;   // e[m], m = 1 .. M
    std::vector<double> mag; // sum_{t < 2m} z_t^2 + 4 sum_{s < m} z_s^2: the scale of e[m]'s rounding
    std::vector<double> z;   // z_t, t = 0 .. 2 len (zero past the record)
};

EndTerms end_terms(const double *u, std::size_t L, std::size_t M, bool from_end)
{
    std::size_t len = 1;
    while (len < M + 1)
        len *= 2;
    EndTerms t;
    t.z.assign(2 * len + 1, 0.0);
    Long run = 0.0L;
    for (std::size_t k = 0; k < std::min(L, 2 * len); ++k) {
        run += from_end ? u[L - 1 - k] : u[k];
        t.z[k + 1] = static_cast<double>(run);
    }
    std::vector<double> cross;
    end_cross_sums(t.z, len, cross);
    t.e.assign(M + 1, 0.0);
    t.mag.assign(M + 1, 0.0);
    // sum_{t=1}^{T} z_t^2 in long double as T advances, read at T = m - 1 and 2m - 1.
    Long q_odd = 0.0L, q_half = 0.0L; // q(2m - 1), q(m - 1)
    std::size_t at = 0;
    for (std::size_t m = 1; m <= M; ++m) {
        for (; at < 2 * m - 1; ++at)
            q_odd += static_cast<Long>(t.z[at + 1]) * t.z[at + 1];
        if (m >= 2)
            q_half += static_cast<Long>(t.z[m - 1]) * t.z[m - 1];
        const Long squares = q_odd + 4.0L * q_half;
        t.e[m] = static_cast<double>(squares - 4.0L * static_cast<Long>(cross[m]));
        t.mag[m] = static_cast<double>(squares);
    }
    return t;
}

} // namespace

AllTauSums oadev_sums_all(const AngleSeries &x, std::size_t M)
{
    const std::size_t N = x.size();
    AllTauSums r;
    r.sum.assign(M + 1, 0.0);
    r.rel_error.assign(M + 1, std::numeric_limits<double>::infinity());
    if (M == 0 || N < 2 * M + 1)
        return r;
    const std::size_t L = N - 1;
    // Increments, then a least-squares line a + b (k - c) removed (any line
    // would do: the ramp's share is put back exactly below; this one makes
    // the products smallest). zL: the detrended increments' sum.
    UninitDoubles uv;
    reserve_huge(uv, L);
    uv.resize(L);
    double su = 0.0, sku = 0.0;
    const double c = static_cast<double>(L - 1) / 2.0;
    for (std::size_t k = 0; k < L; ++k) {
        const double d = x[k + 1] - x[k];
        uv[k] = d;
        su += d;
        sku += (static_cast<double>(k) - c) * d;
    }
    const double Ld = static_cast<double>(L);
    const double a = su / Ld;
    const double b = L > 1 ? sku / (Ld * (Ld * Ld - 1.0) / 12.0) : 0.0; // sum (k - c)^2 = L (L^2 - 1) / 12
    Long zL = 0.0L;
    for (std::size_t k = 0; k < L; ++k) {
        uv[k] = uv[k] - a - b * (static_cast<double>(k) - c);
        zL += uv[k];
    }
    const double *u = uv.data();

    // Three tasks, the autocorrelation and the two ends, on this thread and
    // one more, each taking the next one not yet taken (the results do not
    // depend on which thread computes them).
    EndTerms head, tail;
    std::vector<double> R;
    std::exception_ptr errors[3];
    std::atomic<int> next{0};
    auto take = [&] {
        for (int task; (task = next.fetch_add(1)) < 3;) {
            try {
                if (task == 0)
                    R = autocorrelation(u, L, 2 * M);
                else if (task == 1)
                    head = end_terms(u, L, M, false);
                else
                    tail = end_terms(u, L, M, true);
            } catch (...) {
                errors[task] = std::current_exception();
            }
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

    // The full correlation with the kernel h = (-1 x m, +1 x m):
    // F(m) = sum_k w_m(k) R(|k|), w_m(k) = 2m - 3|k| (|k| <= m), |k| - 2m
    // (m <= |k| < 2m), from prefix sums of R(k) and k R(k).
    std::vector<Long> p0(2 * M), p1(2 * M);
    Long s0 = 0.0L, s1 = 0.0L;
    p0[0] = p1[0] = 0.0L;
    for (std::size_t k = 1; k < 2 * M; ++k) {
        s0 += R[k];
        s1 += static_cast<Long>(k) * R[k];
        p0[k] = s0;
        p1[k] = s1;
    }
    // The ramp's share: d_i = d'_i + b m^2, so S = S' + 2 b m^2 sum_i d'_i +
    // (N - 2m) b^2 m^4, where sum_i d'_i telescopes to the running sums of the
    // detrended angle z at both ends: sum_{i<K} (z_{i+2m} - 2 z_{i+m} + z_i),
    // K = N - 2m, = [Z(N) - Z(2m)] - 2 [Z(N-m) - Z(m)] + Z(N-2m), Z(t) the sum
    // of z_s for s < t; near the end z_{L-t} = z_L - tz_t, tz the tail's
    // running sum (z_L, the detrended increments' sum, is zero but for rounding).
    std::vector<Long> zhead(2 * M + 2, 0.0L), ztail(2 * M + 2, 0.0L); // Z(t) and sum_{t<j} tz_t
    for (std::size_t t = 0; t <= 2 * M; ++t) {
        zhead[t + 1] = zhead[t] + head.z[t];
        ztail[t + 1] = ztail[t] + tail.z[t];
    }
    const double R0 = R[0];
    for (std::size_t m = 1; m <= M; ++m) {
        const Long ml = static_cast<Long>(m);
        const Long F = 2.0L * ml * R0 +
                       2.0L * (2.0L * ml * p0[m] - 3.0L * p1[m] + (p1[2 * m - 1] - p1[m]) -
                               2.0L * ml * (p0[2 * m - 1] - p0[m]));
        const Long s_detrended = F - head.e[m] - tail.e[m];
        // T(j) = Z(N) - Z(N-j), the last j values of z: z_{L-t} = zL - tz_t.
        const Long t_m = ml * zL - ztail[m], t_2m = 2.0L * ml * zL - ztail[2 * m];
        const Long telescoped = -zhead[2 * m] + 2.0L * zhead[m] + 2.0L * t_m - t_2m;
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
                                   4.0 * levels * (head.mag[m] + tail.mag[m]) +
                                   4.0 * static_cast<double>(std::abs(F) + std::abs(head.e[m]) + std::abs(tail.e[m])));
        r.sum[m] = static_cast<double>(s);
        // (16 eps: the floor of any sum's own rounding)
        r.rel_error[m] = s > 0.0L ? err / static_cast<double>(s) + 16.0 * kEps : std::numeric_limits<double>::infinity();
    }
    return r;
}

} // namespace gyrf::core
