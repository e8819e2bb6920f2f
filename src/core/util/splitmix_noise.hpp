// The project's reproducible Gaussian stream: splitmix64 uniforms on (0, 1)
// (Steele, Lea & Flood 2014) and Box-Muller normals, one pair of uniforms
// per normal, the first for the radius. Every closed-loop record and every
// simulated series of libgyrf has been drawn from it, so that a seed keeps
// its record across releases and platforms (unlike <random>'s
// distributions, which are implementation-defined).
#pragma once

#include <cmath>
#include <cstdint>

namespace gyrf::core {

class SplitMixNoise {
public:
    explicit SplitMixNoise(std::uint64_t seed) : s_(seed) {}
    double uniform()
    {
        std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
    }
    double gauss()
    {
        const double radius_draw = uniform(); // drawn first: the order the stream has always had
        const double angle_draw = uniform();
        return std::sqrt(-2.0 * std::log(radius_draw)) * std::cos(6.283185307179586 * angle_draw);
    }
    std::uint64_t state() const { return s_; }

private:
    std::uint64_t s_;
};

} // namespace gyrf::core
