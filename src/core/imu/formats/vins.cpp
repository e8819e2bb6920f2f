// VINS-Mono/Fusion's IMU keys. They propagate their preintegration
// covariance with the noise as per-sample standard deviations: the
// measurement noise enters as n_d with n_d = density sqrt(rate), the bias as
// a white derivative of sd w_d over each step dt (bias variance w_d^2 dt^2
// per step), so w_d = K sqrt(rate) for a continuous random walk K^2 dt per
// step (docs/imu-params.md).
#include "imu/formats/file_text.hpp"
#include "util/number_text.hpp"

#include <algorithm>

namespace gyrf::core::imu {

std::string write_vins(const ImuCharacterisation &c)
{
    require_gyro(c);
    const double r = std::sqrt(c.record.rate_hz), x = c.inflate;
    std::string t = "%YAML:1.0\n" + provenance(c);
    t += "# Discrete (per-sample) values at " + rate_text(c) +
         " Hz, as the VINS preintegration uses them: *_n = density x sqrt(rate), *_w = random walk x sqrt(rate).\n";
    auto field = [&](const char *key, const Chosen &v, const char *unit) {
        t += std::string(key) + ": " + scientific(v.value * r * x) + "  # " + unit + "; " + v.from + "; " +
             (v.resolved && std::isfinite(v.sigma)
                  ? "68 % [" + scientific(std::max(0.0, v.value - v.sigma) * r * x) + ", " +
                        scientific((v.value + v.sigma) * r * x) + "]"
                  : std::string("upper bound (not resolved)")) +
             "\n";
    };
    if (!c.accel.empty()) {
        field("acc_n", c.chosen(true, false), "m/s^2");
        field("acc_w", c.chosen(true, true), "m/s^3");
    } else {
        t += "# no accelerometer in the input: acc_n and acc_w are not written\n";
    }
    field("gyr_n", c.chosen(false, false), "rad/s");
    field("gyr_w", c.chosen(false, true), "rad/s^2");
    if (!c.accel.empty())
        t += "g_norm: 9.80665  # standard gravity; set your local value\n";
    return t;
}

} // namespace gyrf::core::imu
