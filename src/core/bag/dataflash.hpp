// ArduPilot DataFlash logs (.bin), parsed in place from their bytes: the
// self-describing FMT messages (each message type's length, field types and
// column names), FMTU (each field's unit and multiplier ids, which column is
// the instance), MULT and UNIT, the parameters (PARM), and every other
// message indexed per type, skipped by the length its FMT declares. Pure code
// over a byte span, the fuzz surface; no I/O.
//
// Written by hand: no Debian package reads DataFlash (ArduPilot's own reader
// is pymavlink's DFReader, Python, not packaged). The format, from
// ArduPilot's libraries/AP_Logger/LogStructure.h (the message header
// 0xA3 0x95 and the type byte; FMT as type 128 of 89 bytes: Type B, Length
// B, Name char[4], Format char[16], Columns char[64]; the format characters
// and their sizes) and pymavlink's DFReader.py (FORMAT_TO_STRUCT: the
// characters' C types and the scales of c, C, e, E and L;
// DFReader_binary._parse_next: bytes that start no known message are skipped
// until the next header, "APM logs often contain garbage at end"; a message
// cut by the end of the file is not read).
//
// What is refused (Error(bad_data), "NAME: offset N: what"): a file whose
// first bytes are not a message header, an FMT whose format has a character
// that is no DataFlash type or whose length is not the one its format makes,
// an FMT that redefines FMT itself with another layout. What is read with a
// note: a file cut short (read to its last whole message: "cut at offset
// N"), bytes that start no message of a defined type (skipped to the next
// header, as DFReader does; each run's offset and length said).
#pragma once

#include "bag/bytes.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gyrf::core::bag {

// One column of a message type: its name, format character and offset in
// the message's payload (after the 3-byte header).
struct DataflashField {
    std::string name; // "GyrX"
    char type = 'B';  // the FMT character: 'f', 'Q', 'a' (int16[32]), ...
    std::size_t offset = 0;
    char unit = 0, multiplier = 0; // FMTU's ids ('#' unit: the instance column); 0 when none
};

struct DataflashFormat {
    std::uint8_t type = 0;
    std::string name;    // "IMU"
    std::string format;  // "QBffffffIIfBBHH"
    std::size_t length = 0; // the whole message, header included (FMT's Length)
    std::vector<DataflashField> fields;
    std::uint64_t defined_at = 0; // the FMT message's offset
    // The column called name, or nullptr.
    const DataflashField *field(const std::string &name) const;
};

class DataflashLog {
public:
    // Parses the whole log. name stands for the file in messages. Throws
    // Error(bad_data) as said above.
    DataflashLog(ByteSpan bytes, const std::string &name);

    const std::string &name() const { return name_; }
    // Every defined message type, by type byte.
    const std::map<std::uint8_t, DataflashFormat> &formats() const { return formats_; }
    // The format called name ("IMU"), or nullptr.
    const DataflashFormat *find(const std::string &name) const;
    // File offsets of the payloads (after the header) of a type's messages,
    // in file order.
    const std::vector<std::uint64_t> &messages(const DataflashFormat &f) const;
    const std::uint8_t *data(std::uint64_t offset) const { return bytes_.data + (offset - bytes_.origin); }

    // A field's value in a payload, as DFReader gives it: integers exactly
    // (to 2^53), floats, c/C/e/E scaled by 0.01, L by 1e-7; 0 for the text
    // types (n, N, Z) and arrays (a: read with array_value).
    static double value(const DataflashField &f, const std::uint8_t *payload);
    // Element i (0..31) of an 'a' field (int16_t[32]).
    static double array_value(const DataflashField &f, const std::uint8_t *payload, std::size_t i);
    // A text field (n, N, Z) up to its first NUL.
    static std::string text(const DataflashField &f, const std::uint8_t *payload);
    // The payload bytes of a format character; 0 for one that is no type.
    static std::size_t type_size(char c);

    // Parameters (PARM) as first logged; later changes in order.
    const std::map<std::string, double> &parameters() const { return parameters_; }
    struct ParameterChange {
        std::uint64_t time_us;
        std::string name;
        double value;
    };
    const std::vector<ParameterChange> &parameter_changes() const { return parameter_changes_; }
    // MULT: multiplier id -> factor.
    const std::map<char, double> &multipliers() const { return multipliers_; }
    // UNIT: unit id -> label ("rad/s").
    const std::map<char, std::string> &units() const { return units_; }
    // What the reading noticed: the cut, skipped bytes.
    const std::vector<std::string> &notes() const { return notes_; }
    std::uint64_t skipped_bytes() const { return skipped_bytes_; }

private:
    void define(const std::uint8_t *p, std::uint64_t at);
    void define_units(const DataflashFormat &fmtu, const std::uint8_t *p, std::uint64_t at);
    char id_char(double v, const char *what, std::uint64_t at) const;
    void note_skip(std::uint64_t from, std::uint64_t to);
    void finish();

    ByteSpan bytes_;
    std::string name_;
    std::map<std::uint8_t, DataflashFormat> formats_;
    const DataflashFormat *by_type_[256] = {}; // into formats_ (a map's nodes stay put)
    std::vector<std::vector<std::uint64_t>> messages_; // by type byte
    std::map<std::string, double> parameters_;
    std::vector<ParameterChange> parameter_changes_;
    std::map<char, double> multipliers_;
    std::map<char, std::string> units_;
    std::vector<std::string> notes_;
    std::uint64_t skipped_bytes_ = 0, skipped_runs_ = 0, first_skip_at_ = 0;
};

// Whether bytes start as a DataFlash log: a message header and the FMT
// message that defines FMT (A3 95 80 80 59).
bool is_dataflash(const std::uint8_t *head, std::size_t n);

} // namespace gyrf::core::bag
