#include "allan/statistics.hpp"

#include <cmath>
#include <set>

namespace gyrf::core {

void rate_to_angle(const double *y, std::size_t n, double tau0, std::vector<double> &x)
{
    double mean = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        mean += y[i];
    mean /= static_cast<double>(n);
    // Second pass: the mean of the residuals, so a large bias leaves nothing behind.
    double resid = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        resid += y[i] - mean;
    mean += resid / static_cast<double>(n);
    x.resize(n + 1);
    double sum = 0.0, comp = 0.0; // Neumaier summation
    x[0] = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double v = (y[i] - mean) * tau0;
        const double t = sum + v;
        if (std::abs(sum) >= std::abs(v))
            comp += (sum - t) + v;
        else
            comp += (v - t) + sum;
        sum = t;
        x[i + 1] = sum + comp;
    }
}

std::size_t max_averaging_factor(AllanStat stat, std::size_t N)
{
    if (N < 3)
        return 0;
    switch (stat) {
    case AllanStat::oadev: return (N - 1) / 2;                       // N - 2m >= 1
    case AllanStat::adev: return (N - 1) / 2;                        // floor((N-1)/m) >= 2
    case AllanStat::mdev:
    case AllanStat::tdev: return N / 3;                              // N - 3m + 1 >= 1
    case AllanStat::hdev: return N >= 4 ? (N - 1) / 3 : 0;           // floor((N-1)/m) >= 3
    case AllanStat::ohdev: return N >= 4 ? (N - 1) / 3 : 0;          // N - 3m >= 1
    case AllanStat::totdev: return (N - 1) / 2;                      // as Stable32: tau <= T/2
    }
    return 0;
}

namespace {

// Sum of squares with four independent accumulators: lets the compiler keep
// the loop in registers and pipelines; the order of summation differs from a
// naive loop only at rounding level.
template <class F>
double sum_squares(std::size_t count, F term)
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    std::size_t i = 0;
    for (; i + 4 <= count; i += 4) {
        const double a = term(i), b = term(i + 1), c = term(i + 2), d = term(i + 3);
        s0 += a * a;
        s1 += b * b;
        s2 += c * c;
        s3 += d * d;
    }
    for (; i < count; ++i) {
        const double a = term(i);
        s0 += a * a;
    }
    return (s0 + s1) + (s2 + s3);
}

} // namespace

DevPoint allan_deviation(AllanStat stat, const std::vector<double> &xv, std::size_t m, double tau0)
{
    const double *x = xv.data();
    const std::size_t N = xv.size();
    const double tau = static_cast<double>(m) * tau0;
    DevPoint p;
    switch (stat) {
    case AllanStat::oadev: {
        const std::size_t M = N - 2 * m;
        const double s = sum_squares(M, [&](std::size_t i) { return x[i + 2 * m] - 2.0 * x[i + m] + x[i]; });
        p.count = static_cast<double>(M);
        p.dev = std::sqrt(s / (2.0 * static_cast<double>(M) * tau * tau));
        return p;
    }
    case AllanStat::adev: {
        const std::size_t M = (N - 1) / m - 1;
        const double s = sum_squares(M, [&](std::size_t k) {
            const std::size_t i = k * m;
            return x[i + 2 * m] - 2.0 * x[i + m] + x[i];
        });
        p.count = static_cast<double>(M);
        p.dev = std::sqrt(s / (2.0 * static_cast<double>(M) * tau * tau));
        return p;
    }
    case AllanStat::hdev: {
        const std::size_t M = (N - 1) / m - 2;
        const double s = sum_squares(M, [&](std::size_t k) {
            const std::size_t i = k * m;
            return x[i + 3 * m] - 3.0 * x[i + 2 * m] + 3.0 * x[i + m] - x[i];
        });
        p.count = static_cast<double>(M);
        p.dev = std::sqrt(s / (6.0 * static_cast<double>(M) * tau * tau));
        return p;
    }
    case AllanStat::ohdev: {
        const std::size_t M = N - 3 * m;
        const double s = sum_squares(M, [&](std::size_t i) {
            return x[i + 3 * m] - 3.0 * x[i + 2 * m] + 3.0 * x[i + m] - x[i];
        });
        p.count = static_cast<double>(M);
        p.dev = std::sqrt(s / (6.0 * static_cast<double>(M) * tau * tau));
        return p;
    }
    case AllanStat::mdev:
    case AllanStat::tdev: {
        // Inner sums s_j = sum_{i=j}^{j+m-1} (x_{i+2m} - 2 x_{i+m} + x_i), slid
        // along j in O(1) per step. The slide is recomputed from scratch every
        // 1024 steps so rounding cannot accumulate over long records.
        const std::size_t M = N - 3 * m + 1;
        auto second_diff = [&](std::size_t i) { return x[i + 2 * m] - 2.0 * x[i + m] + x[i]; };
        double s = 0.0, total = 0.0;
        for (std::size_t j = 0; j < M; ++j) {
            if (j % 1024 == 0) {
                s = 0.0;
                for (std::size_t i = j; i < j + m; ++i)
                    s += second_diff(i);
            } else {
                s += second_diff(j + m - 1) - second_diff(j - 1);
            }
            total += s * s;
        }
        const double mvar = total / (2.0 * static_cast<double>(m) * static_cast<double>(m) * tau * tau * static_cast<double>(M));
        p.count = static_cast<double>(M);
        p.dev = std::sqrt(mvar);
        if (stat == AllanStat::tdev)
            p.dev *= tau / std::sqrt(3.0);
        return p;
    }
    case AllanStat::totdev: {
        // SP 1065 eq. (25): reflect the series about both ends,
        // x*_{-j} = 2 x_0 - x_j and x*_{N-1+j} = 2 x_{N-1} - x_{N-1-j}, then
        // sum the second differences at i = 1..N-2.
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
        p.count = static_cast<double>(N - 2);
        p.dev = std::sqrt(s / (2.0 * tau * tau * static_cast<double>(N - 2)));
        return p;
    }
    }
    return p;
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
