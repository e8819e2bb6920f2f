#include "allan/stream.hpp"

#include <cmath>

namespace gyrf::core {

AllanStream::AllanStream(double rate_hz, unsigned max_octave) : tau0_(1.0 / rate_hz)
{
    const std::size_t size = std::size_t{1} << (max_octave + 1);
    ring_.assign(size, 0.0);
    mask_ = size - 1;
    for (unsigned k = 0; k <= max_octave; ++k)
    {
        Octave o;
        o.m = std::size_t{1} << k;
        octaves_.push_back(o);
    }
}

void AllanStream::push(const double *y, std::size_t n)
{
    for (std::size_t j = 0; j < n; ++j) {
        if (count_ == 0)
            ref_ = y[j];
        const double v = y[j] - ref_;
        const std::size_t t = count_; // index of this sample
        ++count_;
        for (Octave &o : octaves_) {
            const std::size_t m = o.m;
            // Window B gains y[t] and passes y[t-m] to window A, which drops y[t-2m].
            const double to_a = t >= m ? ring_[(t - m) & mask_] : 0.0;
            const double dropped = t >= 2 * m ? ring_[(t - 2 * m) & mask_] : 0.0;
            o.b += v - to_a;
            o.a += to_a - dropped;
            if (t + 1 >= 2 * m) { // both windows full
                const double d = o.b - o.a;
                o.sq.add(d * d);
                o.terms += 1.0;
            }
        }
        // Written after the reads: slot t & mask_ held y[t - 2^(max_octave+1)],
        // which the largest octave has just dropped.
        ring_[t & mask_] = v;
    }
}

std::vector<AllanStream::Point> AllanStream::result() const
{
    std::vector<Point> out;
    for (const Octave &o : octaves_) {
        if (o.terms < 1.0)
            break;
        const double m = static_cast<double>(o.m);
        // AVAR = tau0^2 sum (B - A)^2 / (2 M tau^2) = sum (B - A)^2 / (2 M m^2).
        const double avar = o.sq.value() / (2.0 * o.terms * m * m);
        out.push_back(Point{m * tau0_, std::sqrt(avar), o.terms});
    }
    return out;
}

} // namespace gyrf::core
