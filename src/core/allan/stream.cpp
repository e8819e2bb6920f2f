#include "allan/stream.hpp"

#include "allan/octave_chain.hpp"
#include "util/huge_pages.hpp"

#include <algorithm>
#include <cmath>

namespace gyrf::core {


AllanStream::AllanStream(double rate_hz, unsigned max_octave) : tau0_(1.0 / rate_hz)
{
    const std::size_t size = std::size_t{1} << (max_octave + 1);
    // Huge pages for the ring (256 MiB at 24 octaves): its 4 KiB page faults
    // were an eighth of a 1e8-sample stream's time.
    reserve_huge(ring_, size);
    ring_.assign(size, 0.0);
    mask_ = size - 1;
    for (unsigned k = 0; k <= max_octave; ++k)
        m_.push_back(std::size_t{1} << k);
    block_.assign(m_.size(), 0.0);
    sq_.assign(m_.size(), Sum{});
    fresh_.assign(std::min<std::size_t>(kFlushEvery, m_.back()), 0.0);
}

void AllanStream::flush()
{
    for (std::size_t k = 0; k < m_.size(); ++k) {
        sq_[k].add(block_[k]);
        block_[k] = 0.0;
    }
}

namespace {
// sum over t of (p[i] - 2 p[i - m] + p[i - 2m])^2 for i = i0 .. i0 + len - 1 of
// a ring of angles (indices taken mod the ring's size mask + 1), in runs
// where none of the three indices wraps: straight loops the compiler
// vectorises, three sequential streams per octave for the prefetcher.
double second_difference_sq(const double *ring, std::size_t mask, std::size_t m, std::size_t i0, std::size_t len)
{
    double acc = 0.0;
    const std::size_t size = mask + 1;
    while (len > 0) {
        const std::size_t a = i0 & mask, b = (i0 - m) & mask, c = (i0 - 2 * m) & mask;
        const std::size_t run = std::min({len, size - a, size - b, size - c});
        const double *pa = ring + a, *pb = ring + b, *pc = ring + c;
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        std::size_t i = 0;
        for (; i + 4 <= run; i += 4) {
            const double d0 = pa[i] - 2.0 * pb[i] + pc[i], d1 = pa[i + 1] - 2.0 * pb[i + 1] + pc[i + 1];
            const double d2 = pa[i + 2] - 2.0 * pb[i + 2] + pc[i + 2], d3 = pa[i + 3] - 2.0 * pb[i + 3] + pc[i + 3];
            s0 += d0 * d0;
            s1 += d1 * d1;
            s2 += d2 * d2;
            s3 += d3 * d3;
        }
        for (; i < run; ++i) {
            const double d = pa[i] - 2.0 * pb[i] + pc[i];
            s0 += d * d;
        }
        acc += (s0 + s1) + (s2 + s3);
        i0 += run;
        len -= run;
    }
    return acc;
}

// The same for a chain of K octaves m[0..K), each twice the one before,
// side by side (allan/octave_chain.hpp: P(i - 2 m_k) is P(i - m_{k+1}), K + 2
// ring streams instead of 3 K; the streaming pass is bound by the ring's
// traffic), in runs where no stream wraps. Adds octave k's sum to out[k].
void chain_difference_sq(std::size_t K, const double *ring, std::size_t mask, const std::size_t *m, std::size_t i0,
                         std::size_t len, double *out)
{
    const std::size_t size = mask + 1;
    while (len > 0) {
        // Streams: P(i), P(i - m_0), P(i - m_1), ..., P(i - m_{K-1}), P(i - 2 m_{K-1}).
        std::size_t at[kMaxChain + 2];
        at[0] = i0 & mask;
        for (std::size_t k = 0; k < K; ++k)
            at[k + 1] = (i0 - m[k]) & mask;
        at[K + 1] = (i0 - 2 * m[K - 1]) & mask;
        std::size_t run = len;
        const double *q[kMaxChain + 2];
        for (std::size_t j = 0; j < K + 2; ++j) {
            run = std::min(run, size - at[j]);
            q[j] = ring + at[j];
        }
        chain_sums(K, q, run, out);
        i0 += run;
        len -= run;
    }
}
} // namespace

// The ring holds the angle P(s) = sum_{i < s} (y_i - ref) at slot s & mask
// (P(0) = 0), and the term of octave m at sample t is
// P(t+1) - 2 P(t+1-m) + P(t+1-2m) = B - A, the two window sums, counted from
// t + 1 = 2m on. Blocks of samples are taken octave by octave (instead of
// sample by sample with 25 octaves' reads interleaved, twice the time): the
// largest octave first, whose P(t+1-2m) shares its slot with P(t+1), then
// the block's angles are stored and every other octave reads the ring.
void AllanStream::push(const double *y, std::size_t n)
{
    const std::size_t K = m_.size();
    const std::size_t top = m_[K - 1];
    // At most the largest m per block: its P(t+1-m) must be older than the block.
    const std::size_t B = std::min<std::size_t>(kFlushEvery, top);
    double *ring = ring_.data();
    if (count_ == 0 && n > 0)
        ref_ = y[0];
    for (std::size_t done = 0; done < n;) {
        const std::size_t len = std::min(B, n - done);
        const std::size_t t0 = count_; // first sample of the block
        // The block's angles P(t0+1 .. t0+len), from the compensated P(t0).
        double *fresh = fresh_.data();
        const double start = angle_ + angle_comp_;
        // As four quarters at once (four chains of additions instead of one
        // waiting on each addition's latency), each quarter then moved by the
        // sum of the quarters before it.
        double local = 0.0;
        const std::size_t q = len / 4;
        const double *yb = y + done;
        double acc[4] = {0.0, 0.0, 0.0, 0.0};
        for (std::size_t j = 0; j < q; ++j)
            for (std::size_t c = 0; c < 4; ++c) {
                acc[c] += yb[c * q + j] - ref_;
                fresh[c * q + j] = acc[c];
            }
        for (std::size_t c = 0; c < 4; ++c) {
            double *f = fresh + c * q;
            for (std::size_t j = 0; j < q; ++j)
                f[j] = start + (local + f[j]);
            local += acc[c];
        }
        for (std::size_t i = 4 * q; i < len; ++i) {
            local += yb[i] - ref_;
            fresh[i] = start + local;
        }
        // The largest octave: P(t+1) from the block, the others from the ring.
        if (t0 + len >= 2 * top) {
            const std::size_t first = t0 + 1 >= 2 * top ? 0 : 2 * top - 1 - t0; // t + 1 >= 2m
            double acc = 0.0;
            for (std::size_t i = first; i < len; ++i) {
                const std::size_t s = t0 + 1 + i;
                const double d = fresh[i] - 2.0 * ring[(s - top) & mask_] + ring[(s - 2 * top) & mask_];
                acc += d * d;
            }
            block_[K - 1] += acc;
        }
        for (std::size_t i = 0; i < len; ++i)
            ring[(t0 + 1 + i) & mask_] = fresh[i];
        for (std::size_t k = 0; k + 1 < K;) {
            const std::size_t m = m_[k];
            if (t0 + len < 2 * m)
                break; // no term yet here, nor at any larger octave
            // Up to four octaves below the largest whose terms cover the whole block: as one chain.
            std::size_t c = 0;
            while (c < 4 && k + c + 1 < K && t0 + 1 >= 2 * m_[k + c])
                ++c;
            if (c >= 2) {
                chain_difference_sq(c, ring, mask_, &m_[k], t0 + 1, len, &block_[k]);
            } else {
                const std::size_t first = t0 + 1 >= 2 * m ? 0 : 2 * m - 1 - t0;
                block_[k] += second_difference_sq(ring, mask_, m, t0 + 1 + first, len - first);
                c = 1;
            }
            k += c;
        }
        // P(t0 + len) kept as a compensated sum: its rounding does not grow with the count.
        const double t = angle_ + local;
        angle_comp_ += std::abs(angle_) >= std::abs(local) ? (angle_ - t) + local : (local - t) + angle_;
        angle_ = t;
        count_ += len;
        done += len;
        flush();
    }
}

std::vector<AllanStream::Point> AllanStream::result() const
{
    std::vector<Point> out;
    for (std::size_t k = 0; k < m_.size(); ++k) {
        // Terms: the samples t with both windows full, t + 1 >= 2m.
        if (count_ + 1 <= 2 * m_[k])
            break;
        const double terms = static_cast<double>(count_ + 1 - 2 * m_[k]);
        const double mm = static_cast<double>(m_[k]);
        // AVAR = tau0^2 sum (B - A)^2 / (2 M tau^2) = sum (B - A)^2 / (2 M m^2).
        const double avar = (sq_[k].value() + block_[k]) / (2.0 * terms * mm * mm);
        out.push_back(Point{mm * tau0_, std::sqrt(avar), terms});
    }
    return out;
}

} // namespace gyrf::core
