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

#include <cstring>

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t *data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t *data, std::size_t size, std::size_t max_size, unsigned seed)
{
    fuzz_defs::Rng r(seed);
    if (fuzz_defs::pick(r, 10) < 6)
        return LLVMFuzzerMutate(data, size, max_size);
    const bool ros1 = true;
    std::string def = fuzz_defs::generate(r, ros1);
    for (unsigned k = fuzz_defs::pick(r, 3); k > 0; --k)
        def = fuzz_defs::edit(r, def);
    const std::string file = fuzz_defs::rosbag1_file(r, def);
    if (file.size() > max_size)
        return LLVMFuzzerMutate(data, size, max_size);
    std::memcpy(data, file.data(), file.size());
    return file.size();
}
#endif
