#include "imu/closed_loop_sim.hpp"

#include "allan/stream.hpp"
#include "util/error.hpp"
#include "util/splitmix_noise.hpp"

#include <cmath>

namespace gyrf::core::imu {

using core::SplitMixNoise; // util/splitmix_noise.hpp

SimulatedAllan simulate_allan(const std::array<double, 5> &terms, double rate_hz, std::size_t n, std::uint64_t seed,
                              std::size_t max_m)
{
    const double dt = 1.0 / rate_hz, T = static_cast<double>(n) * dt;
    const double Q = terms[0], N = terms[1], B = terms[2], K = terms[3], R = terms[4];
    unsigned octave = 0;
    while (octave < 40 && (std::size_t(1) << (octave + 1)) <= max_m)
        ++octave;
    AllanStream stream(rate_hz, octave);

    SplitMixNoise noise(seed);
    // Flicker: poles three per decade; uniform innovations of the same
    // variance (the sum of ~20 poles is Gaussian to the eye, and the Allan
    // variance sees second moments only; a uniform costs a tenth of a normal).
    const double ratio = std::pow(10.0, 1.0 / 3.0), pole_var = B * B / M_PI * std::log(ratio);
    std::vector<double> phi, step, state;
    if (B > 0.0)
        for (double fc = 0.01 / T; fc <= 0.5 * rate_hz; fc *= ratio) {
            const double p = std::exp(-2.0 * M_PI * fc * dt);
            phi.push_back(p);
            step.push_back(std::sqrt(pole_var * (1.0 - p * p)) * std::sqrt(12.0));
            state.push_back(std::sqrt(pole_var) * noise.gauss());
        }
    const double white_sd = N / std::sqrt(dt), rw_step = K * std::sqrt(dt);
    double angle_prev = Q * noise.gauss(), walk = 0.0;
    constexpr std::size_t kBlock = 1 << 16;
    std::vector<double> y(kBlock);
    for (std::size_t start = 0; start < n; start += kBlock) {
        const std::size_t len = std::min(kBlock, n - start);
        for (std::size_t i = 0; i < len; ++i) {
            double v = 0.0;
            if (Q > 0.0) {
                const double a = Q * noise.gauss();
                v += (a - angle_prev) / dt;
                angle_prev = a;
            }
            if (N > 0.0)
                v += white_sd * noise.gauss();
            for (std::size_t c = 0; c < phi.size(); ++c) {
                state[c] = phi[c] * state[c] + step[c] * (noise.uniform() - 0.5);
                v += state[c];
            }
            if (K > 0.0) {
                walk += rw_step * noise.gauss();
                v += walk;
            }
            v += R * static_cast<double>(start + i) * dt;
            if (!std::isfinite(v))
                fail(ErrorKind::bad_data, "closed-loop check: the simulated record is not finite");
            y[i] = v;
        }
        stream.push(y.data(), len);
    }
    SimulatedAllan out;
    for (const auto &p : stream.result()) {
        out.tau.push_back(p.tau);
        out.dev.push_back(p.dev);
    }
    return out;
}

} // namespace gyrf::core::imu
