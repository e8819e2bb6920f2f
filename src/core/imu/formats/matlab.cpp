// MATLAB's imuSensor: gyroparams/accelparams take per-axis vectors:
// NoiseDensity (rad/s/sqrt(Hz), m/s^2/sqrt(Hz)), BiasInstability (rad/s,
// m/s^2: the Allan floor / 0.664), RandomWalk (rad/s*sqrt(Hz),
// m/s^2*sqrt(Hz): K). An axis with no floor writes 0 there.
#include "imu/formats/file_text.hpp"
#include "util/number_text.hpp"

namespace gyrf::core::imu {

std::string write_matlab(const ImuCharacterisation &c)
{
    require_gyro(c);
    std::string t = provenance(c, '%');
    auto vec = [&](const std::vector<AxisCharacterisation> &axes, auto get) {
        std::string v = "[";
        for (std::size_t i = 0; i < axes.size(); ++i)
            v += (i ? " " : "") + scientific(get(axes[i]));
        return v + "]";
    };
    const double x = c.inflate;
    auto N = [&](const AxisCharacterisation &a) { return a.N.written() * x; };
    auto K = [&](const AxisCharacterisation &a) { return a.K.written() * x; };
    auto B = [&](const AxisCharacterisation &a) {
        return (std::isfinite(a.bias_instability) ? a.bias_instability : 0.0) * x;
    };
    const std::string rate = rate_text(c);
    t += "gyro = gyroparams('NoiseDensity', " + vec(c.gyro, N) + ", ...  % rad/s/sqrt(Hz)\n"
         "    'BiasInstability', " + vec(c.gyro, B) + ", ...  % rad/s (Allan floor / 0.664)\n"
         "    'RandomWalk', " + vec(c.gyro, K) + ");  % rad/s*sqrt(Hz)\n";
    if (!c.accel.empty()) {
        t += "accel = accelparams('NoiseDensity', " + vec(c.accel, N) + ", ...  % m/s^2/sqrt(Hz)\n"
             "    'BiasInstability', " + vec(c.accel, B) + ", ...  % m/s^2\n"
             "    'RandomWalk', " + vec(c.accel, K) + ");  % m/s^2*sqrt(Hz)\n";
        t += "imu = imuSensor('accel-gyro', 'SampleRate', " + rate + ", 'Gyroscope', gyro, 'Accelerometer', accel);\n";
    } else {
        t += "imu = imuSensor('accel-gyro', 'SampleRate', " + rate + ", 'Gyroscope', gyro);\n";
    }
    return t;
}

} // namespace gyrf::core::imu
