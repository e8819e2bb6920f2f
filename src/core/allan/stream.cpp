#include "allan/stream.hpp"

#include <cmath>

namespace gyrf::core {


AllanStream::AllanStream(double rate_hz, unsigned max_octave) : tau0_(1.0 / rate_hz)
{
    const std::size_t size = std::size_t{1} << (max_octave + 1);
    ring_.assign(size, 0.0);
    mask_ = size - 1;
    for (unsigned k = 0; k <= max_octave; ++k)
        m_.push_back(std::size_t{1} << k);
    a_.assign(m_.size(), 0.0);
    b_.assign(m_.size(), 0.0);
    block_.assign(m_.size(), 0.0);
    sq_.assign(m_.size(), Sum{});
}

void AllanStream::flush()
{
    for (std::size_t k = 0; k < m_.size(); ++k) {
        sq_[k].add(block_[k]);
        block_[k] = 0.0;
    }
    unflushed_ = 0;
}

void AllanStream::push(const double *y, std::size_t n)
{
    const std::size_t K = m_.size();
    const std::size_t *m = m_.data();
    double *a = a_.data(), *b = b_.data(), *block = block_.data();
    const double *ring = ring_.data();
    for (std::size_t j = 0; j < n; ++j) {
        if (count_ == 0)
            ref_ = y[j];
        const double v = y[j] - ref_;
        const std::size_t t = count_; // index of this sample
        ++count_;
        while (steady_ < K && 2 * m[steady_] <= t)
            ++steady_;
        // Window B gains y[t] and passes y[t-m] to window A, which drops y[t-2m].
        for (std::size_t k = 0; k < steady_; ++k) {
            const double to_a = ring[(t - m[k]) & mask_];
            const double dropped = ring[(t - 2 * m[k]) & mask_];
            b[k] += v - to_a;
            a[k] += to_a - dropped;
            const double d = b[k] - a[k];
            block[k] += d * d;
        }
        for (std::size_t k = steady_; k < K; ++k) { // still filling (t < 2m)
            const double to_a = t >= m[k] ? ring[(t - m[k]) & mask_] : 0.0;
            b[k] += v - to_a;
            a[k] += to_a;
            if (t + 1 == 2 * m[k]) { // both windows just became full
                const double d = b[k] - a[k];
                block[k] += d * d;
            }
        }
        // Written after the reads: slot t & mask_ held y[t - 2^(max_octave+1)],
        // which the largest octave has just dropped.
        ring_[t & mask_] = v;
        if (++unflushed_ == kFlushEvery)
            flush();
    }
    flush();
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
