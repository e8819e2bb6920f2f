#include "imu/formats/file_text.hpp"

#include "util/number_text.hpp"
#include "util/error.hpp"

#include "gyrf/gyrf-version.h"

#include <algorithm>

namespace gyrf::core::imu {

std::string provenance(const ImuCharacterisation &c, char comment)
{
    const std::string h(1, comment);
    std::string text = h + " Written by libgyrf " GYRF_VERSION_STRING " from " + c.record.file + " (" +
                       std::to_string(c.samples()) + " samples at " + rate_text(c) + " Hz, " +
                       (std::isfinite(c.hours()) ? fixed(c.hours(), 2) : "-") + " h)\n";
    const bool worst = c.choice == Choice::worst;
    text += h + " Single-valued fields take the " + (worst ? "worst axis" : "mean of the axes") +
            " (--choose); conventions: docs/imu-params.md of libgyrf.\n";
    if (c.inflate != 1.0)
        text += h + " INFLATED: every noise value below is the measured one x " + general(c.inflate, 6) +
                " (--inflate), on purpose.\n";
    for (const std::string &w : c.warnings())
        text += h + " WARNING: " + w + "\n";
    return text;
}

std::string interval_comment(const Chosen &c, double scale)
{
    if (!c.resolved)
        return "upper bound (the record does not resolve it)";
    if (!std::isfinite(c.sigma))
        return "";
    return "68 % [" + scientific(std::max(0.0, c.value - c.sigma) * scale) + ", " +
           scientific((c.value + c.sigma) * scale) + "]";
}

std::string rate_text(const ImuCharacterisation &c)
{
    return std::isfinite(c.record.rate_hz) ? general(c.record.rate_hz, 6) : "-";
}

void require_gyro(const ImuCharacterisation &c)
{
    if (c.gyro.empty())
        fail(ErrorKind::state, "no gyro axis: add at least one axis in deg/s or rad/s before writing");
}

} // namespace gyrf::core::imu
