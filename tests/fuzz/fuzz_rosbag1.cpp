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

#if defined(GYRF_FUZZ_MUTATOR)
// Under libFuzzer (tests/fuzz/run-libfuzzer.sh): besides byte mutations, a
// small file around a definition mutated by structure (definition_mutator.hpp).
#include "definition_mutator.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t *data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t *data, std::size_t size, std::size_t max_size, unsigned seed)
{
    return fuzz_defs::mutate_file(data, size, max_size, seed, true, LLVMFuzzerMutate, fuzz_defs::rosbag1_file);
}
#endif
