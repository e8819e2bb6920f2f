// exp(x) for x <= 0, written so the compiler can vectorise loops over it.
// Why hand-written: the particle filters call exp once per particle and step
// (the log weights), and libm's scalar exp was 12 % of the RPF's time; this
// form (Cody-Waite reduction, degree-13 Taylor polynomial, exponent built in
// integer arithmetic) compiles to straight-line SIMD code. Accuracy: within
// 2 ulp of libm on [-708, 0] (tests/unit/test_core.cpp); below -708 it
// returns exp(-708) = 3.3e-308 (no branch, so loops vectorise; as a particle
// weight against the largest, which is 1, that is as good as 0).
#pragma once

#include <algorithm>
#include <cstdint>

namespace gyrf::core {

inline double exp_nonpositive(double x)
{
    const double xc = x > -708.0 ? x : -708.0; // maxsd: no branch
    // k = round(x / ln 2) by the 1.5 * 2^52 shifter; its low bits hold k.
    constexpr double kShifter = 0x1.8p52, kLog2e = 1.4426950408889634;
    constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10; // fdlibm
    const double t = xc * kLog2e + kShifter;
    const double k = t - kShifter;
    const double r = (xc - k * kLn2Hi) - k * kLn2Lo; // |r| <= ln2 / 2
    // exp(r) = sum r^i / i!, i = 0..13: truncation below 2e-17 relative at |r| = 0.347.
    double p = 1.0 / 6227020800.0;
    p = p * r + 1.0 / 479001600.0;
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // 2^k as a double: (k + 1023) in the exponent field (k >= -1022 here).
    // (__builtin_bit_cast, GCC >= 11 and Clang: std::memcpy here kept the
    // temporaries in memory and stopped the vectoriser.)
    const auto tb = __builtin_bit_cast(std::int64_t, t);
    const auto sb = __builtin_bit_cast(std::int64_t, kShifter);
    const double scale = __builtin_bit_cast(double, (tb - sb + 1023) << 52);
    return p * scale;
}

} // namespace gyrf::core
