// The closed-loop check of an IMU characterisation: a rate record simulated
// from fitted IEEE Std 952 terms at the data's rate and length, and its
// overlapping Allan deviation at octave averaging factors.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gyrf::core::imu {

struct SimulatedAllan {
    std::vector<double> tau, dev; // octave taus (s), OADEV (rate unit)
};

// terms: Q, N, B, K, R in the base units of the noise fit (Q [U], N
// [U/sqrt(s)], B [U/s], K [U/s/sqrt(s)], R [U/s^2]); n samples at rate_hz;
// OADEV at m = 1, 2, 4, ... <= max_m. The record is generated and analysed
// block by block (memory O(max_m), not O(n)):
//  - Q: white angle noise of sd Q, differenced: (q_{k+1} - q_k) / dt;
//  - N: white rate noise of sd N / sqrt(dt);
//  - B: flicker rate noise as a sum of first-order Gauss-Markov processes
//    with corner frequencies three per decade from 0.01 / T to rate / 2,
//    each of variance h_{-1} ln(10^(1/3)), h_{-1} = B^2 / pi (the classic
//    pole-sum approximation of 1/f: sum_c 4 s^2 tau_c / (1 + (2 pi f tau_c)^2)
//    over log-spaced poles integrates to (pi / 2) K / (f ln r) per their
//    spacing r; within about 1 % between the poles);
//  - K: a random walk of step K sqrt(dt);
//  - R: a ramp R t.
// The same seed gives the same record on every platform (splitmix64 and
// Box-Muller, not <random>, whose distributions are implementation-defined).
// Throws Error (bad_data) when the terms make a record that is not finite.
SimulatedAllan simulate_allan(const std::array<double, 5> &terms, double rate_hz, std::size_t n, std::uint64_t seed,
                              std::size_t max_m);

} // namespace gyrf::core::imu
