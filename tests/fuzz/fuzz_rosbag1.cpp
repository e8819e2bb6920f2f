// libFuzzer target: a ROS 1 bag's bytes (records, index, chunks, codecs).
#include "bag/rosbag1.hpp"
#include "bag_fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    try {
        gyrf::core::bag::Rosbag1Container bag({data, size, 0}, "fuzz.bag");
        drain(bag);
    } catch (const gyrf::core::Error &) {
    }
    return 0;
}
