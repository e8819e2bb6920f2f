// The per-handle random source of the particle filters: xoshiro256++
// (Blackman & Vigna 2019), seeded through splitmix64, with uniform and
// Gaussian variates. Written here rather than taken from <random> so that the
// same seed gives bit-identical output with any C++ library: the standard
// distributions are implementation-defined.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace gyrf::core {

class Rng {
public:
    explicit Rng(std::uint64_t seed = 1) { reseed(seed); }
    void reseed(std::uint64_t seed)
    {
        std::uint64_t z = seed;
        for (auto &s : s_) {
            z += 0x9e3779b97f4a7c15ull;
            std::uint64_t x = z;
            x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
            x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
            s = x ^ (x >> 31);
        }
        has_spare_ = false;
    }
    std::uint64_t next()
    {
        const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }
    // Uniform on [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    // Uniform on (0, 1]: safe for log.
    double uniform_open0() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }
    // Standard normal by the ziggurat method (Marsaglia & Tsang 2000, 128
    // layers), in the double-precision form of Doornik (2005, "An improved
    // ziggurat method"): layer index and abscissa from separate bits of one
    // 64-bit draw. About 99 % of draws cost one multiply and one compare.
    double normal()
    {
        // Fast path inline (about 99 % of draws); the rest out of line.
        const std::uint64_t bits = next();
        const unsigned i = static_cast<unsigned>(bits & 127u);
        const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0; // (-1, 1)
        const Ziggurat &z = ziggurat();
        if (std::abs(u) < z.ratio[i])
            return u * z.x[i]; // inside the layer's rectangle below the curve
        return normal_slow(i, u);
    }
    // Standard normal, Marsaglia's polar method (two variates per accepted pair).
    double normal_polar()
    {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        double u, v, s;
        do {
            u = 2.0 * uniform() - 1.0;
            v = 2.0 * uniform() - 1.0;
            s = u * u + v * v;
        } while (s >= 1.0 || s == 0.0);
        const double f = std::sqrt(-2.0 * std::log(s) / s);
        spare_ = v * f;
        has_spare_ = true;
        return u * f;
    }
    // Exponential(1).
    double exponential() { return -std::log(uniform_open0()); }

private:
    // The ziggurat's rare branches for a draw (layer i, u) that missed the
    // rectangle: the tail or the wedge, then fresh draws as needed.
    __attribute__((noinline)) double normal_slow(unsigned i, double u)
    {
        const Ziggurat &z = ziggurat();
        for (;;) {
            const double x = u * z.x[i];
            if (std::abs(u) < z.ratio[i])
                return x;
            if (i == 0) { // base layer beyond r: the tail, Marsaglia (1964)
                double a, b;
                do {
                    a = -std::log(uniform_open0()) / kR;
                    b = -std::log(uniform_open0());
                } while (2.0 * b < a * a);
                return u < 0.0 ? -(kR + a) : kR + a;
            }
            const double f_lo = z.f[i], f_hi = z.f[i + 1];
            if (f_lo + uniform() * (f_hi - f_lo) < std::exp(-0.5 * x * x))
                return x;
            const std::uint64_t bits = next();
            i = static_cast<unsigned>(bits & 127u);
            u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
        }
    }
    static constexpr double kR = 3.442619855899;            // Marsaglia & Tsang (2000), 128 layers
    static constexpr double kV = 9.91256303526217e-3;       // area of each layer
    struct Ziggurat {
        std::array<double, 129> x{}; // x[0] = v / f(r), x[1] = r, ..., x[128] = 0
        std::array<double, 129> f{}; // f(x[i]) = exp(-x[i]^2 / 2)
        std::array<double, 128> ratio{};
        Ziggurat()
        {
            x[0] = kV / std::exp(-0.5 * kR * kR);
            x[1] = kR;
            for (int i = 1; i < 127; ++i)
                x[i + 1] = std::sqrt(-2.0 * std::log(kV / x[i] + std::exp(-0.5 * x[i] * x[i])));
            x[128] = 0.0;
            for (int i = 0; i <= 128; ++i)
                f[i] = std::exp(-0.5 * x[i] * x[i]);
            for (int i = 0; i < 128; ++i)
                ratio[i] = x[i + 1] / x[i];
        }
    };
    static const Ziggurat &ziggurat()
    {
        static const Ziggurat table; // immutable after construction (thread-safe init)
        return table;
    }
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t s_[4];
    double spare_ = 0.0;
    bool has_spare_ = false;
};

} // namespace gyrf::core
