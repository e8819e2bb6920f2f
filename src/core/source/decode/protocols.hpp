// Byte-stream decoders for IMUs on a serial port. Each is a pure state
// machine over bytes (feed any chunking; the result is the same), bounded in
// memory, resynchronising after garbage and counting what it rejected, so it
// can be fuzzed (tests/fuzz). Output: angular rate x, y, z per sample.
//  - ASCII lines: configurable separator and columns (the unit is the sender's).
//  - VectorNav $VNYMR / $VNIMU sentences, NMEA-like, XOR checksum "*hh"
//    (VectorNav VN-100 user manual, ASCII output; gyro fields in rad/s).
//  - WitMotion binary frames: 0x55 0x52, 8 data bytes (int16 little-endian
//    wx, wy, wz, temperature), one byte-sum checksum; rate = v / 32768 x 2000
//    deg/s; 0x55 0x51 the acceleration, v / 32768 x 16 g (WitMotion WT901
//    protocol manual).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace gyrf::core {

struct RateSample {
    std::array<double, 3> rate{};  // x, y, z in the decoder's unit()
    std::array<double, 3> accel{}; // x, y, z in m/s^2, when the decoder has_accel()
};

struct DecoderStats {
    std::uint64_t samples = 0;          // rate samples produced
    std::uint64_t other_frames = 0;     // well-formed frames of other kinds (ignored)
    std::uint64_t checksum_errors = 0;  // frames with a wrong checksum (dropped)
    std::uint64_t malformed = 0;        // lines/sentences that did not parse (dropped)
    std::uint64_t skipped_bytes = 0;    // bytes discarded while resynchronising
};

class ProtocolDecoder {
public:
    virtual ~ProtocolDecoder() = default;
    // Consumes n bytes; appends every complete sample to out.
    virtual void feed(const std::uint8_t *data, std::size_t n, std::vector<RateSample> &out) = 0;
    virtual const char *unit() const = 0; // "rad/s", "deg/s" or "input unit"
    // Whether every sample carries an accelerometer reading (accel=1).
    virtual bool has_accel() const { return false; }
    const DecoderStats &stats() const { return stats_; }

protected:
    DecoderStats stats_;
};

// separator: ',' ';' '\t', or ' ' for any whitespace; columns: three 0-based
// field indices (x, y, z). Lines longer than 4096 bytes are dropped.
std::unique_ptr<ProtocolDecoder> make_ascii_decoder(char separator, std::array<unsigned, 3> columns);
// accel: also the accelerometer, in m/s^2 (VectorNav: the sentences' accel
// fields; WitMotion: the 0x51 frame before each 0x52, int16 / 32768 x 16 g,
// g = 9.80665 m/s^2; a 0x52 frame with no 0x51 since the previous one gives
// no sample and counts as malformed).
std::unique_ptr<ProtocolDecoder> make_vectornav_decoder(bool accel = false);
std::unique_ptr<ProtocolDecoder> make_witmotion_decoder(bool accel = false);

// By name with default options: "ascii" (comma, columns 0,1,2),
// "vectornav", "witmotion"; nullptr for an unknown name.
std::unique_ptr<ProtocolDecoder> make_protocol_decoder(const std::string &name);

// A protocol's options from a source URI (key -> value, e.g. sep=tab).
using ProtocolOptions = std::map<std::string, std::string>;

// One serial protocol: what the source URI's proto= names, the options it
// takes, and how its decoder is made. A new protocol is its decoder and one
// row in protocols.cpp; the C API, the tool and the fuzz target enumerate
// the table.
struct ProtocolInfo {
    const char *name;        // proto= value ("witmotion")
    const char *description; // one line for help text
    const char *options[4];  // its own URI keys (nullptr-terminated), besides baud, proto and rate
    // Throws invalid_argument (naming the key) for a bad option value.
    std::unique_ptr<ProtocolDecoder> (*make)(const ProtocolOptions &options);
};

// Row i (0, 1, ...; nullptr past the last) and the row named `name`
// (nullptr for none).
const ProtocolInfo *find_protocol(int index);
const ProtocolInfo *find_protocol(const std::string &name);
// "ascii, vectornav or witmotion": every name, for messages.
std::string protocol_names();

} // namespace gyrf::core
