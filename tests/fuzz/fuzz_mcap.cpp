// libFuzzer target: an MCAP file's bytes (summary, chunks, CRCs, codecs).
#include "bag/mcap.hpp"
#include "bag_fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    try {
        gyrf::core::bag::McapContainer bag({data, size, 0}, "fuzz.mcap");
        drain(bag);
    } catch (const gyrf::core::Error &) {
    }
    return 0;
}
