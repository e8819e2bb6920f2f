// PX4 ULog (.ulg) files, parsed in place from their bytes: the header, the
// definitions (flag bits, formats with nested types and arrays, info and
// multi-info, parameters and their defaults), the subscriptions of the data
// section with each multi-instance topic apart (multi_id), the data messages
// indexed per subscription, the dropouts (a gap of known length), logged
// text, and appended data (the flag bits' offsets). Pure code over a byte
// span, the fuzz surface; no I/O.
//
// Written by hand: no Debian package reads ULog (PX4's own readers are
// pyulog, Python, and ulog_cpp, not packaged). The format, from PX4's
// "ULog File Format" page (docs.px4.io, dev_log/ulog_file_format) and its
// reference reader pyulog (pyulog/core.py: `ULog._load_file` reads data up
// to each appended offset and then from it; `_MessageAddLogged` flattens
// nested types and arrays as "name[i].field" and drops trailing `_padding`
// fields; a data message may stop before the trailing padding).
//
// What is refused (Error(bad_data), "NAME: offset N: what"): a file that does
// not start with the ULog magic, unknown incompatible flag bits, a format
// that does not parse or names a type never defined, a subscription to a
// format never defined, data for a subscription never made, data of a size
// its format cannot have. What is read with a note: a file cut short (read
// to its last whole message: "cut at offset N"), message types this reader
// does not know (skipped by their declared size, counted).
#pragma once

#include "bag/bytes.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace gyrf::core::bag {

enum class UlogType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64, boolean, character };

// One flattened field of a message format: "timestamp", "gyro_rad[2]",
// "samples[3].x" (nested types and arrays expanded as pyulog names them).
struct UlogField {
    std::string name;
    UlogType type = UlogType::uint8;
    std::size_t offset = 0; // in the message's data (after the 2-byte msg_id)
};

struct UlogFormat {
    std::string name;
    std::vector<UlogField> fields; // trailing padding dropped
    std::size_t size = 0;          // bytes up to the end of the last field kept
    std::size_t full_size = 0;     // with the trailing padding
    // The field called name, or nullptr.
    const UlogField *field(const std::string &name) const;
};

// A logged topic instance: the 'A' message that starts it and its data.
struct UlogSubscription {
    std::uint16_t msg_id = 0;
    std::uint8_t multi_id = 0;
    std::string name;              // the format's name: "sensor_gyro"
    const UlogFormat *format = nullptr;
    std::uint64_t messages = 0;
    std::uint64_t first_us = 0, last_us = 0; // its messages' "timestamp" field (0, 0 when none)
    const UlogField *timestamp = nullptr;    // that field, or nullptr
};

// One data message: where its data lies in the file.
struct UlogMessage {
    std::uint64_t offset = 0;   // file offset of the data (after msg_id)
    std::uint32_t size = 0;     // bytes of data
};

struct UlogDropout {
    std::uint64_t after_us = 0;   // the last timestamp read before it
    std::uint16_t duration_ms = 0;
    std::uint64_t offset = 0;
};

class UlogLog {
public:
    // Parses the whole log. name stands for the file in messages. Throws
    // Error(bad_data) as said above.
    UlogLog(ByteSpan bytes, const std::string &name);

    const std::string &name() const { return name_; }
    std::uint8_t version() const { return version_; }
    std::uint64_t start_us() const { return start_us_; }
    bool appended() const { return appended_; }

    const std::vector<UlogSubscription> &subscriptions() const { return subscriptions_; }
    // The subscription with this name and multi_id, or nullptr.
    const UlogSubscription *find(const std::string &name, std::uint8_t multi_id) const;
    // Its data messages in file order.
    const std::vector<UlogMessage> &messages(const UlogSubscription &s) const;
    // A message's data bytes.
    const std::uint8_t *data(const UlogMessage &m) const { return bytes_.data + (m.offset - bytes_.origin); }

    // Info ('I', and the first value of each 'M' key), as text: strings as
    // they are, numbers in decimal.
    const std::map<std::string, std::string> &info() const { return info_; }
    // Parameters ('P' of the definitions; later changes in parameter_changes).
    const std::map<std::string, double> &parameters() const { return parameters_; }
    struct ParameterChange {
        std::uint64_t after_us;
        std::string name;
        double value;
    };
    const std::vector<ParameterChange> &parameter_changes() const { return parameter_changes_; }
    const std::vector<UlogDropout> &dropouts() const { return dropouts_; }
    // Logged text ('L', 'C'): (timestamp us, level, text).
    struct LoggedText {
        std::uint64_t us;
        int level;
        std::string text;
    };
    const std::vector<LoggedText> &logged() const { return logged_; }
    // What the reading noticed: the cut, unknown message types skipped.
    const std::vector<std::string> &notes() const { return notes_; }

    // A field's value in a message's data, as double (an integer exactly up
    // to 2^53). data must hold the field (size() bytes of the format).
    static double value(const UlogField &f, const std::uint8_t *data);
    // Element i of an array whose element 0 is f ("x[0]"), the same way.
    static double value_at(const UlogField &f, const std::uint8_t *data, std::size_t i)
    {
        return value_of(f.type, data + f.offset + i * type_size(f.type));
    }
    static double value_of(UlogType t, const std::uint8_t *p);
    static std::size_t type_size(UlogType t);

private:
    void parse_format(ByteReader &r, std::size_t n);
    void resolve_formats();
    void read_data(ByteReader &r, std::uint64_t until);
    void key_value(const std::uint8_t *p, std::size_t n, std::uint64_t at, std::string &key, std::string &type,
                   std::string &text, double &number);

    ByteSpan bytes_;
    std::string name_;
    std::uint8_t version_ = 0;
    std::uint64_t start_us_ = 0, last_us_ = 0;
    bool appended_ = false;
    std::vector<std::uint64_t> appended_offsets_;
    // Format texts by name (with the offset of their message), then resolved.
    std::map<std::string, std::pair<std::string, std::uint64_t>> format_text_;
    std::map<std::string, UlogFormat> formats_;
    std::vector<UlogSubscription> subscriptions_;
    std::map<std::uint16_t, std::size_t> by_msg_id_;
    std::vector<std::vector<UlogMessage>> messages_;
    std::map<std::string, std::string> info_;
    std::map<std::string, double> parameters_;
    std::vector<ParameterChange> parameter_changes_;
    std::vector<UlogDropout> dropouts_;
    std::vector<LoggedText> logged_;
    std::vector<std::string> notes_;
    std::map<char, std::uint64_t> unknown_types_;
};

// Whether bytes start with the ULog magic ("ULog" 01 12 35).
bool is_ulog(const std::uint8_t *head, std::size_t n);

} // namespace gyrf::core::bag
