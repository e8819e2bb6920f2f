// libFuzzer target: a message definition and a payload. Input: one byte
// choosing the wire format (even: CDR, odd: ROS 1), the definition text up to
// the first NUL, then the serialized message. The root type is pkg/T.
#include "bag/msg_decode.hpp"
#include "util/error.hpp"

#include <cstring>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    if (size < 2)
        return 0;
    const auto format = data[0] % 2 ? gyrf::core::bag::WireFormat::ros1 : gyrf::core::bag::WireFormat::cdr;
    const auto *text = reinterpret_cast<const char *>(data + 1);
    const void *nul = std::memchr(text, 0, size - 1);
    const std::size_t text_len = nul ? static_cast<std::size_t>(static_cast<const char *>(nul) - text) : size - 1;
    const std::uint8_t *payload = data + 1 + text_len + (nul ? 1 : 0);
    const std::size_t payload_len = size - 1 - text_len - (nul ? 1 : 0);
    try {
        const gyrf::core::bag::MessageSchema schema("pkg/T", std::string(text, text_len));
        const gyrf::core::bag::ImuDecoder decoder(schema, format, "");
        gyrf::core::bag::ImuValues v;
        decoder.decode(payload, payload_len, v);
    } catch (const gyrf::core::Error &) {
    }
    return 0;
}

#if defined(GYRF_FUZZ_MUTATOR)
// Under libFuzzer (tests/fuzz/run-libfuzzer.sh): definitions mutated by
// structure (definition_mutator.hpp) as often as by bytes.
#include "definition_mutator.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t *data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t *data, std::size_t size, std::size_t max_size, unsigned seed)
{
    fuzz_defs::Rng r(seed);
    if (size < 2 || fuzz_defs::pick(r, 10) < 3)
        return LLVMFuzzerMutate(data, size, max_size);
    const auto *text = reinterpret_cast<const char *>(data + 1);
    const void *nul = std::memchr(text, 0, size - 1);
    const std::size_t text_len = nul ? static_cast<std::size_t>(static_cast<const char *>(nul) - text) : size - 1;
    const bool ros1 = data[0] % 2 != 0;
    std::string def = fuzz_defs::pick(r, 2) ? fuzz_defs::generate(r, ros1) : std::string(text, text_len);
    for (unsigned k = fuzz_defs::pick(r, 3); k > 0; --k)
        def = fuzz_defs::edit(r, def);
    std::string payload = fuzz_defs::payload(r, !ros1);
    std::string out = std::string(1, static_cast<char>(data[0])) + def + std::string(1, '\0') + payload;
    if (out.size() > max_size)
        return LLVMFuzzerMutate(data, size, max_size);
    std::memcpy(data, out.data(), out.size());
    return out.size();
}
#endif
