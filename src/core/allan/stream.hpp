// Streaming overlapping Allan deviation at octave averaging factors.
#pragma once

#include <cstddef>
#include <vector>

namespace gyrf::core {

// For each m = 2^k (k = 0..max_octave) keeps the running sums over the last two
// windows of m rate samples, A = sum y[t-2m, t-m) and B = sum y[t-m, t), and
// accumulates (B - A)^2: tau0^2 (B - A)^2 is the squared second difference of
// the angle, x_{i+2m} - 2 x_{i+m} + x_i. Samples are taken relative to the first
// one (a constant offset changes nothing), and every running sum is
// Neumaier-compensated, so nothing grows with the record length. One ring
// buffer of 2^(max_octave+1) samples serves every m.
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
    struct Octave {
        std::size_t m;
        double a = 0.0, b = 0.0;
        Sum sq;
        double terms = 0.0;
    };
    double tau0_;
    std::vector<double> ring_; // last ring_.size() samples (relative to ref_)
    std::size_t mask_;
    std::vector<Octave> octaves_;
    double ref_ = 0.0;
    std::size_t count_ = 0;
};

} // namespace gyrf::core
