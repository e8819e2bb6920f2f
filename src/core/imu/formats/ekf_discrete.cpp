#include "imu/formats/ekf_discrete.hpp"

#include "util/number_text.hpp"

#include <algorithm>
#include <cmath>

namespace gyrf::core::imu {

EkfValue ekf_value(const ImuCharacterisation &c, const EkfParameter &p, double dt)
{
    EkfValue v;
    v.from = c.chosen(p.accelerometer, p.random_walk);
    v.inflate = c.inflate;
    v.bench = v.from.value * c.inflate / std::sqrt(dt);
    v.written = std::clamp(v.bench, p.min, p.max);
    v.below_min = v.bench < p.min;
    v.above_max = v.bench > p.max;
    return v;
}

std::string ekf_comment(const EkfParameter &p, const EkfValue &v, double dt)
{
    const char *term = p.random_walk ? "random walk K" : "noise density N";
    std::string t = "# " + std::string(p.name) + ": the bench " + term + " " + scientific(v.from.value, 4) +
                    " (" + v.from.from + (v.from.resolved ? "" : ", an upper bound") + ")" +
                    (v.inflate != 1.0 ? " x " + general(v.inflate, 6) + " (--inflate)" : std::string()) + " / sqrt(" +
                    general(dt, 6) +
                    " s) = " + scientific(v.bench, 4) + " " + p.unit + "; firmware default " +
                    general(p.firmware_default, 6) + " (" + general(p.firmware_default / v.bench, 3) +
                    " x the bench value)\n";
    if (v.below_min)
        t += "# " + std::string(p.name) + ": below the parameter's minimum " + general(p.min, 6) +
             ": the minimum is written\n";
    if (v.above_max)
        t += "# " + std::string(p.name) + ": above the parameter's maximum " + general(p.max, 6) +
             ": the maximum is written\n";
    if (v.written < p.firmware_default / 3.0)
        t += "# WARNING: " + std::string(p.name) +
             " is far below the firmware default. A static bench log holds no vibration, no temperature swing "
             "and no\n# WARNING: motor noise: in flight the sensor's noise is higher. Fly with it only after "
             "checking the EKF's innovations.\n";
    return t;
}

} // namespace gyrf::core::imu
