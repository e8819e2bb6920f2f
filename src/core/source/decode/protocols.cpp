#include "source/decode/protocols.hpp"

#include "util/error.hpp"
#include "util/name_table.hpp"

#include <cstdio>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace gyrf::core {

namespace {

constexpr std::size_t kMaxLine = 4096;

// Splits a line into fields by sep (' ' = runs of whitespace).
std::vector<std::string> fields_of(const std::string &line, char sep)
{
    std::vector<std::string> out;
    if (sep == ' ') {
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
                ++i;
            std::size_t j = i;
            while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j])))
                ++j;
            if (j > i)
                out.push_back(line.substr(i, j - i));
            i = j;
        }
        return out;
    }
    std::size_t start = 0;
    for (;;) {
        const std::size_t pos = line.find(sep, start);
        out.push_back(line.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
        if (pos == std::string::npos)
            return out;
        start = pos + 1;
    }
}

bool to_double(const std::string &s, double &v)
{
    if (s.empty() || std::isspace(static_cast<unsigned char>(s[0])))
        return false;
    char *end = nullptr;
    errno = 0;
    v = std::strtod(s.c_str(), &end);
    while (end && *end && std::isspace(static_cast<unsigned char>(*end)))
        ++end;
    return end != s.c_str() && *end == '\0' && std::isfinite(v) && errno != ERANGE;
}

// Line framing shared by the text protocols: bytes up to '\n' ('\r' dropped);
// an overlong line is discarded up to its end and counted.
class LineFramer {
public:
    template <class OnLine>
    void feed(const std::uint8_t *data, std::size_t n, DecoderStats &stats, OnLine on_line)
    {
        for (std::size_t i = 0; i < n; ++i) {
            const char c = static_cast<char>(data[i]);
            if (c == '\n') {
                if (overlong_)
                    ++stats.malformed;
                else if (!line_.empty())
                    on_line(line_);
                line_.clear();
                overlong_ = false;
            } else if (c != '\r') {
                if (line_.size() < kMaxLine)
                    line_ += c;
                else {
                    overlong_ = true;
                    ++stats.skipped_bytes;
                }
            }
        }
    }

private:
    std::string line_;
    bool overlong_ = false;
};

class AsciiDecoder final : public ProtocolDecoder {
public:
    AsciiDecoder(char sep, std::array<unsigned, 3> cols) : sep_(sep), cols_(cols) {}
    void feed(const std::uint8_t *data, std::size_t n, std::vector<RateSample> &out) override
    {
        framer_.feed(data, n, stats_, [&](const std::string &line) {
            if (line[0] == '#')
                return; // comment or header marker
            const std::vector<std::string> f = fields_of(line, sep_);
            RateSample s;
            for (int k = 0; k < 3; ++k)
                if (cols_[k] >= f.size() || !to_double(f[cols_[k]], s.rate[k])) {
                    ++stats_.malformed;
                    return;
                }
            out.push_back(s);
            ++stats_.samples;
        });
    }
    const char *unit() const override { return "input unit"; }

private:
    char sep_;
    std::array<unsigned, 3> cols_;
    LineFramer framer_;
};

int hex_digit(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1;
}

class VectorNavDecoder final : public ProtocolDecoder {
public:
    explicit VectorNavDecoder(bool accel) : accel_(accel) {}
    bool has_accel() const override { return accel_; }
    void feed(const std::uint8_t *data, std::size_t n, std::vector<RateSample> &out) override
    {
        framer_.feed(data, n, stats_, [&](const std::string &raw) {
            // Garbage before the sentence start is skipped (and counted).
            const std::size_t dollar = raw.find('$');
            if (dollar == std::string::npos) {
                stats_.skipped_bytes += raw.size();
                return;
            }
            stats_.skipped_bytes += dollar;
            const std::string line = raw.substr(dollar);
            const std::size_t star = line.rfind('*');
            if (star == std::string::npos || star + 3 != line.size()) {
                ++stats_.malformed;
                return;
            }
            const int h = hex_digit(line[star + 1]), l = hex_digit(line[star + 2]);
            unsigned char sum = 0;
            for (std::size_t i = 1; i < star; ++i)
                sum = static_cast<unsigned char>(sum ^ static_cast<unsigned char>(line[i]));
            if (h < 0 || l < 0) {
                ++stats_.malformed;
                return;
            }
            if (sum != static_cast<unsigned char>(h * 16 + l)) {
                ++stats_.checksum_errors;
                return;
            }
            const std::vector<std::string> f = fields_of(line.substr(0, star), ',');
            // $VNYMR: yaw, pitch, roll, mag xyz, accel xyz, gyro xyz (12 fields);
            // $VNIMU: mag xyz, accel xyz, gyro xyz, temperature, pressure (11).
            std::size_t first = 0;
            if (f[0] == "$VNYMR" && f.size() == 13)
                first = 10;
            else if (f[0] == "$VNIMU" && f.size() == 12)
                first = 7;
            else if (f[0].compare(0, 3, "$VN") == 0 && f[0] != "$VNYMR" && f[0] != "$VNIMU") {
                ++stats_.other_frames;
                return;
            } else {
                ++stats_.malformed;
                return;
            }
            RateSample s;
            for (int k = 0; k < 3; ++k)
                if (!to_double(f[first + static_cast<std::size_t>(k)], s.rate[k]) ||
                    (accel_ && !to_double(f[first - 3 + static_cast<std::size_t>(k)], s.accel[k]))) {
                    ++stats_.malformed;
                    return;
                }
            out.push_back(s);
            ++stats_.samples;
        });
    }
    const char *unit() const override { return "rad/s"; }

private:
    LineFramer framer_;
    bool accel_;
};

class WitMotionDecoder final : public ProtocolDecoder {
public:
    explicit WitMotionDecoder(bool accel) : accel_(accel) {}
    bool has_accel() const override { return accel_; }
    void feed(const std::uint8_t *data, std::size_t n, std::vector<RateSample> &out) override
    {
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint8_t b = data[i];
            if (have_ == 0) {
                if (b != 0x55) {
                    ++stats_.skipped_bytes;
                    continue;
                }
            } else if (have_ == 1 && (b < 0x50 || b > 0x5F)) {
                // Not a frame type: drop the 0x55 and look again at this byte.
                ++stats_.skipped_bytes;
                have_ = 0;
                if (b != 0x55) {
                    ++stats_.skipped_bytes;
                    continue;
                }
            }
            frame_[have_++] = b;
            if (have_ < kFrame)
                continue;
            unsigned sum = 0;
            for (std::size_t k = 0; k + 1 < kFrame; ++k)
                sum += frame_[k];
            if ((sum & 0xFFu) != frame_[kFrame - 1]) {
                // Wrong checksum: drop the 0x55 and rescan the rest of the frame.
                ++stats_.checksum_errors;
                ++stats_.skipped_bytes;
                std::uint8_t rest[kFrame - 1];
                std::memcpy(rest, frame_ + 1, kFrame - 1);
                have_ = 0;
                feed(rest, kFrame - 1, out);
                continue;
            }
            have_ = 0;
            if (accel_ && frame_[1] == 0x51) {
                for (int k = 0; k < 3; ++k)
                    accel_value_[k] = word(k) / 32768.0 * 16.0 * kStandardGravity;
                accel_fresh_ = true;
                ++stats_.other_frames;
                continue;
            }
            if (frame_[1] != 0x52) {
                ++stats_.other_frames;
                continue;
            }
            if (accel_ && !accel_fresh_) {
                ++stats_.malformed; // a rate frame with no acceleration frame since the last one
                continue;
            }
            RateSample s;
            for (int k = 0; k < 3; ++k)
                s.rate[k] = word(k) / 32768.0 * 2000.0;
            if (accel_) {
                s.accel = accel_value_;
                accel_fresh_ = false;
            }
            out.push_back(s);
            ++stats_.samples;
        }
    }
    const char *unit() const override { return "deg/s"; }

private:
    static constexpr std::size_t kFrame = 11;
    static constexpr double kStandardGravity = 9.80665; // m/s^2 (CGPM 1901)
    // Data word k of the frame: int16, little-endian.
    double word(int k) const
    {
        return static_cast<std::int16_t>(static_cast<std::uint16_t>(frame_[2 + 2 * k]) |
                                         static_cast<std::uint16_t>(frame_[3 + 2 * k] << 8));
    }
    std::uint8_t frame_[kFrame] = {};
    std::size_t have_ = 0;
    bool accel_;
    bool accel_fresh_ = false;
    std::array<double, 3> accel_value_{};
};

} // namespace

std::unique_ptr<ProtocolDecoder> make_ascii_decoder(char separator, std::array<unsigned, 3> columns)
{
    return std::make_unique<AsciiDecoder>(separator, columns);
}
std::unique_ptr<ProtocolDecoder> make_vectornav_decoder(bool accel) { return std::make_unique<VectorNavDecoder>(accel); }
std::unique_ptr<ProtocolDecoder> make_witmotion_decoder(bool accel) { return std::make_unique<WitMotionDecoder>(accel); }

namespace {
// ascii options: sep=comma|tab|space|semicolon, cols=X,Y,Z (0-based fields).
std::unique_ptr<ProtocolDecoder> make_ascii(const ProtocolOptions &options)
{
    char sep = ',';
    if (const auto it = options.find("sep"); it != options.end()) {
        const std::string &v = it->second;
        sep = v == "comma" ? ',' : v == "tab" ? '\t' : v == "space" ? ' ' : v == "semicolon" ? ';' : '\0';
        if (sep == '\0')
            fail(ErrorKind::invalid_argument, "sep=" + v + ": comma, tab, space or semicolon");
    }
    std::array<unsigned, 3> cols{0, 1, 2};
    if (const auto it = options.find("cols"); it != options.end()) {
        const std::string &v = it->second;
        unsigned a, b, c;
        char tail;
        if (std::sscanf(v.c_str(), "%u,%u,%u%c", &a, &b, &c, &tail) != 3)
            fail(ErrorKind::invalid_argument, "cols=" + v + ": three 0-based field numbers X,Y,Z");
        cols = {a, b, c};
    }
    return make_ascii_decoder(sep, cols);
}
// accel=0|1: also the accelerometer (six channels).
bool accel_option(const ProtocolOptions &options)
{
    const auto it = options.find("accel");
    if (it == options.end() || it->second == "0")
        return false;
    if (it->second == "1")
        return true;
    fail(ErrorKind::invalid_argument, "accel=" + it->second + ": 0 or 1");
}
std::unique_ptr<ProtocolDecoder> make_vectornav(const ProtocolOptions &o) { return make_vectornav_decoder(accel_option(o)); }
std::unique_ptr<ProtocolDecoder> make_witmotion(const ProtocolOptions &o) { return make_witmotion_decoder(accel_option(o)); }

const ProtocolInfo kProtocols[] = {
    {"witmotion", "WitMotion binary frames 0x55 0x52 (deg/s); accel=1: with the 0x51 acceleration (m/s^2)",
     {"accel", nullptr}, make_witmotion},
    {"vectornav", "VectorNav $VNYMR / $VNIMU ASCII sentences (rad/s); accel=1: with their acceleration (m/s^2)",
     {"accel", nullptr}, make_vectornav},
    {"ascii", "one sample per text line: sep=comma|tab|space|semicolon, cols=X,Y,Z", {"sep", "cols", nullptr},
     make_ascii},
};
} // namespace

const ProtocolInfo *find_protocol(int index)
{
    return row_of_value(kProtocols, index);
}

const ProtocolInfo *find_protocol(const std::string &name)
{
    return row_of_name(kProtocols, name.c_str());
}

std::string protocol_names()
{
    std::string out;
    const std::size_t n = sizeof kProtocols / sizeof kProtocols[0];
    for (std::size_t i = 0; i < n; ++i)
        out += std::string(i == 0 ? "" : i + 1 == n ? " or " : ", ") + kProtocols[i].name;
    return out;
}

std::unique_ptr<ProtocolDecoder> make_protocol_decoder(const std::string &name)
{
    const ProtocolInfo *p = find_protocol(name);
    return p ? p->make({}) : nullptr;
}

} // namespace gyrf::core
