// Streaming overlapping Allan deviation at octave averaging factors.
#pragma once

#include <cstddef>
#include <vector>

namespace gyrf::core {

// For each m = 2^k (k = 0..max_octave) accumulates (B - A)^2, A and B the
// sums of the two last windows of m rate samples: tau0^2 (B - A)^2 is the
// squared second difference of the angle, x_{i+2m} - 2 x_{i+m} + x_i, and is
// computed as that, from a ring of the angles (the running sum of the samples
// taken relative to the first one, compensated across blocks). The squares are
// summed in plain doubles over blocks of at most kFlushEvery samples and the
// block sums Neumaier-compensated into each octave's total, so the error does
// not grow with the record length. One ring buffer of 2^(max_octave+1) angles
// serves every m: memory 8 * 2^(max_octave+1) bytes (256 MiB at max_octave 24).
class AllanStream {
public:
    AllanStream(double rate_hz, unsigned max_octave);
    void push(const double *y, std::size_t n);
    struct Point {
        double tau, dev, count;
    };
    std::vector<Point> result() const;
    std::size_t samples() const { return count_; }
    double tau0() const { return tau0_; }

private:
    struct Sum {
        double s = 0.0, c = 0.0;
        void add(double v)
        {
            const double t = s + v;
            if ((s >= 0 ? s : -s) >= (v >= 0 ? v : -v))
                c += (s - t) + v;
            else
                c += (v - t) + s;
            s = t;
        }
        double value() const { return s + c; }
    };
    static constexpr std::size_t kFlushEvery = 4096;
    void flush();
    double tau0_;
    std::vector<double> ring_;  // the angles P(s) of the last ring_.size() samples, at slot s & mask_
    std::vector<double> fresh_; // the angles of the block being added
    double angle_ = 0.0, angle_comp_ = 0.0; // P(count_), compensated
    std::size_t mask_;
    std::vector<std::size_t> m_; // 2^k
    std::vector<double> block_;  // sum of (B - A)^2 since the last flush
    std::vector<Sum> sq_;        // compensated totals
    double ref_ = 0.0;
    std::size_t count_ = 0;
};

} // namespace gyrf::core
