// A gyro's rate output simulated from IEEE Std 952 terms, sample by sample,
// for the monitor's tests: white rate noise N (sd N sqrt(rate)), bias
// instability B as flicker rate noise, rate random walk K (step K sqrt(dt)).
// The flicker is the classic pole sum: first-order Gauss-Markov processes
// with corners three per decade from 1e-5 Hz to rate / 2, each of variance
// h_-1 ln(10^(1/3)) with h_-1 = B^2 / pi (so AVAR's floor is (2 ln 2 / pi)
// B^2, IEEE 952 Annex C); a slow pole is updated every 2^j samples, its
// step made exact for that interval. Terms can be changed between samples
// (a sensor that degrades). splitmix64 and Box-Muller: the same record on
// every platform. Written for the tests: the library's own simulator
// (core/imu/closed_loop_sim) hands out Allan curves, not samples.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace gyrf_test {

class ImuNoiseSim {
public:
    ImuNoiseSim(double rate_hz, double n, double b, double k, std::uint64_t seed)
        : rate_(rate_hz), dt_(1.0 / rate_hz), state_(seed)
    {
        set_terms(n, b, k);
        const double per_decade = 3.0;
        for (double f = 1e-5; f < rate_hz / 2.0; f *= std::pow(10.0, 1.0 / per_decade)) {
            Pole p;
            const double tau_c = 1.0 / (2.0 * M_PI * f);
            p.every = 1;
            while (tau_c / (static_cast<double>(p.every) * dt_) > 40.0 && p.every < (1u << 20))
                p.every *= 2;
            p.a = std::exp(-static_cast<double>(p.every) * dt_ / tau_c);
            p.x = normal() * unit_sd_;
            poles_.push_back(p);
        }
    }
    // The terms from the next sample on (B's change rescales the flicker).
    void set_terms(double n, double b, double k)
    {
        white_sd_ = n * std::sqrt(rate_);
        flicker_scale_ = b / unit_b_;
        walk_sd_ = k * std::sqrt(dt_);
    }
    double next()
    {
        double flicker = 0.0;
        for (Pole &p : poles_) {
            if (count_ % p.every == 0)
                p.x = p.a * p.x + std::sqrt(1.0 - p.a * p.a) * unit_sd_ * normal();
            flicker += p.x;
        }
        ++count_;
        walk_ += walk_sd_ * normal();
        return white_sd_ * normal() + flicker_scale_ * flicker + walk_;
    }

private:
    struct Pole {
        double a = 0.0, x = 0.0;
        std::uint64_t every = 1;
    };
    double normal()
    {
        if (have_spare_) {
            have_spare_ = false;
            return spare_;
        }
        const double u1 = (static_cast<double>(bits() >> 11) + 0.5) * 0x1.0p-53;
        const double u2 = static_cast<double>(bits() >> 11) * 0x1.0p-53;
        const double r = std::sqrt(-2.0 * std::log(u1));
        spare_ = r * std::sin(2.0 * M_PI * u2);
        have_spare_ = true;
        return r * std::cos(2.0 * M_PI * u2);
    }
    std::uint64_t bits()
    {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }

    // The poles are drawn for B = unit_b_ and scaled: h_-1 = B^2 / pi.
    static constexpr double unit_b_ = 1.0;
    const double unit_sd_ = std::sqrt(unit_b_ * unit_b_ / M_PI * std::log(std::pow(10.0, 1.0 / 3.0)));
    double rate_, dt_;
    std::uint64_t state_;
    double white_sd_ = 0.0, flicker_scale_ = 0.0, walk_sd_ = 0.0, walk_ = 0.0;
    std::vector<Pole> poles_;
    std::uint64_t count_ = 0;
    bool have_spare_ = false;
    double spare_ = 0.0;
};

} // namespace gyrf_test
