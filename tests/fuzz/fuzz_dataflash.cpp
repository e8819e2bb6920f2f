// libFuzzer target: an ArduPilot DataFlash log's bytes (FMT, FMTU, UNIT,
// MULT, PARM, any message type, bytes that start no message), then every IMU
// topic read sample by sample.
#include "bag/dataflash.hpp"
#include "bag/dataflash_imu.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    try {
        const gyrf::core::bag::DataflashLog log({data, size, 0}, "fuzz.bin");
        std::vector<std::int64_t> t;
        std::vector<double> g, a;
        std::vector<std::string> notes;
        for (const gyrf::core::bag::DataflashImuTopic &topic : gyrf::core::bag::dataflash_imu_topics(log))
            gyrf::core::bag::read_dataflash_imu(log, topic, "fuzz.bin", t, g, a, notes);
    } catch (const gyrf::core::Error &) {
    }
    return 0;
}
