// libFuzzer target: a PX4 ULog's bytes (header, flag bits, formats, info,
// parameters, subscriptions, data, appended offsets), then every IMU topic
// read sample by sample.
#include "bag/ulog.hpp"
#include "bag/ulog_imu.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    try {
        const gyrf::core::bag::UlogLog log({data, size, 0}, "fuzz.ulg");
        std::vector<std::int64_t> t;
        std::vector<double> g, a;
        for (const gyrf::core::bag::UlogImuTopic &topic : gyrf::core::bag::ulog_imu_topics(log))
            gyrf::core::bag::read_ulog_imu(log, topic, "fuzz.ulg", t, g, a);
    } catch (const gyrf::core::Error &) {
    }
    return 0;
}
