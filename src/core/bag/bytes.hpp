// Bounds-checked little-endian reads over a byte span, for the bag formats'
// records (MCAP, ROS 1 bag, CDR payloads). Pure code: no I/O. Every failure
// throws Error(bad_data) with the file offset of the read that did not fit, so
// a truncated or corrupt file is reported where it breaks.
#pragma once

#include "util/error.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace gyrf::core::bag {

// A span of a file's bytes: data[0] lies at file offset `origin`.
struct ByteSpan {
    const std::uint8_t *data = nullptr;
    std::size_t size = 0;
    std::uint64_t origin = 0;

    ByteSpan sub(std::size_t at, std::size_t n) const { return {data + at, n, origin + at}; }
};

// "FILE: offset N: what" (the file name is prefixed by the caller's context).
[[noreturn]] inline void fail_at(const std::string &context, std::uint64_t offset, const std::string &what)
{
    fail(ErrorKind::bad_data, context + ": offset " + std::to_string(offset) + ": " + what);
}

// A flight log's stamp in us (an integer field read as double) as ns, or
// Error(bad_data) at offset for one that no int64 ns stamp holds (negative,
// not a number, or past 2^63 ns: about 292 years).
inline std::int64_t us_to_ns(double us, const std::string &context, std::uint64_t offset)
{
    if (!(us >= 0.0 && us < 9.2e15))
        fail_at(context, offset, "time stamp " + std::to_string(us) + " us: no ns stamp holds it");
    return static_cast<std::int64_t>(us) * 1000;
}

// A field's value (read as double) as a whole number in [0, max], or
// Error(bad_data) at offset: a count or an instance that a definition made a
// float, negative or past what it can be.
inline std::uint64_t whole_number(double v, double max, const char *what, const std::string &context,
                                  std::uint64_t offset)
{
    if (!(v >= 0.0 && v <= max) || v != static_cast<double>(static_cast<std::uint64_t>(v)))
        fail_at(context, offset, std::string(what) + " " + std::to_string(v) + ": not a whole number up to " +
                                     std::to_string(static_cast<std::uint64_t>(max)));
    return static_cast<std::uint64_t>(v);
}

class ByteReader {
public:
    ByteReader(ByteSpan span, const std::string *context) : s_(span), context_(context) {}

    std::size_t pos() const { return pos_; }
    std::size_t left() const { return s_.size - pos_; }
    std::uint64_t offset() const { return s_.origin + pos_; }
    bool at_end() const { return pos_ == s_.size; }
    const std::uint8_t *here() const { return s_.data + pos_; }

    void need(std::size_t n, const char *what) const
    {
        if (n > s_.size - pos_)
            fail_at(*context_, offset(),
                    std::string("truncated ") + what + " (needs " + std::to_string(n) + " bytes, " +
                        std::to_string(s_.size - pos_) + " left)");
    }
    template <class T> T le(const char *what)
    {
        need(sizeof(T), what);
        T v;
        std::memcpy(&v, s_.data + pos_, sizeof v); // the formats are little-endian, as is every target here
        pos_ += sizeof v;
        return v;
    }
    std::uint8_t u8(const char *what) { return le<std::uint8_t>(what); }
    std::uint16_t u16(const char *what) { return le<std::uint16_t>(what); }
    std::uint32_t u32(const char *what) { return le<std::uint32_t>(what); }
    std::uint64_t u64(const char *what) { return le<std::uint64_t>(what); }

    ByteSpan bytes(std::size_t n, const char *what)
    {
        need(n, what);
        const ByteSpan out = s_.sub(pos_, n);
        pos_ += n;
        return out;
    }
    // A uint32 length and that many bytes.
    std::string_view string32(const char *what)
    {
        const std::uint32_t n = u32(what);
        const ByteSpan b = bytes(n, what);
        return {reinterpret_cast<const char *>(b.data), b.size};
    }
    void skip(std::size_t n, const char *what)
    {
        need(n, what);
        pos_ += n;
    }
    void seek(std::size_t at) { pos_ = at <= s_.size ? at : s_.size; }
    const std::string &context() const { return *context_; }

private:
    ByteSpan s_;
    std::size_t pos_ = 0;
    const std::string *context_;
};

} // namespace gyrf::core::bag
