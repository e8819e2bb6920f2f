// Streaming overlapping Allan deviation at octave averaging factors.
#pragma once

#include <cstddef>
#include <vector>

namespace gyrf::core {

// For each m = 2^k (k = 0..max_octave) keeps the running sums over the last two
// windows of m rate samples, A = sum y[t-2m, t-m) and B = sum y[t-m, t), and
// accumulates (B - A)^2: tau0^2 (B - A)^2 is the squared second difference of
// the angle, x_{i+2m} - 2 x_{i+m} + x_i. Samples are taken relative to the first
// one (a constant offset changes nothing); the squares are summed in plain
// doubles over blocks of at most kFlushEvery samples and the block sums
// Neumaier-compensated into each octave's total, so the error does not grow
// with the record length. One ring buffer of 2^(max_octave+1) samples serves
// every m: memory 8 * 2^(max_octave+1) bytes (256 MiB at max_octave 24).
// The octaves are held as arrays, and those whose windows have both been full
// for a while are updated in one branch-free loop per sample.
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
    std::vector<double> ring_; // last ring_.size() samples (relative to ref_)
    std::size_t mask_;
    std::vector<std::size_t> m_; // 2^k
    std::vector<double> a_, b_;  // the two window sums per octave
    std::vector<double> block_;  // sum of (B - A)^2 since the last flush
    std::vector<Sum> sq_;        // compensated totals
    std::size_t steady_ = 0;     // octaves 0..steady_-1 have 2m <= t for every later t
    std::size_t unflushed_ = 0;
    double ref_ = 0.0;
    std::size_t count_ = 0;
};

} // namespace gyrf::core
