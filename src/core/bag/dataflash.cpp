#include "bag/dataflash.hpp"

#include <cmath>
#include <cstring>

namespace gyrf::core::bag {

namespace {

constexpr std::uint8_t kHead1 = 0xA3, kHead2 = 0x95;
constexpr std::uint8_t kFmtType = 128;
constexpr std::size_t kHeader = 3;
// FMT's own definition, which every log opens with and every reader assumes
// (LogStructure.h, LOG_FORMAT_MSG; DFReader_binary.__init__ predefines it).
constexpr std::size_t kFmtLength = 89;
constexpr const char *kFmtFormat = "BBnNZ";
constexpr const char *kFmtColumns = "Type,Length,Name,Format,Columns";

template <class T> T load(const std::uint8_t *p)
{
    T v;
    std::memcpy(&v, p, sizeof v); // DataFlash is little-endian, as every target here
    return v;
}

// IEEE 754 binary16 ('g', struct's "e") to double.
double half_to_double(std::uint16_t h)
{
    const int sign = (h >> 15) & 1, exponent = (h >> 10) & 0x1f, mantissa = h & 0x3ff;
    double v;
    if (exponent == 0)
        v = std::ldexp(mantissa, -24);
    else if (exponent == 31)
        v = mantissa ? NAN : INFINITY;
    else
        v = std::ldexp(mantissa + 1024, exponent - 25);
    return sign ? -v : v;
}

std::string cstring(const std::uint8_t *p, std::size_t n)
{
    std::size_t len = 0;
    while (len < n && p[len] != 0)
        ++len;
    return std::string(reinterpret_cast<const char *>(p), len);
}

std::vector<std::string> split_columns(const std::string &s)
{
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = s.find(',', start);
        out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos)
            return out;
        start = comma + 1;
    }
}

} // namespace

bool is_dataflash(const std::uint8_t *head, std::size_t n)
{
    return n >= 3 && head[0] == kHead1 && head[1] == kHead2 && head[2] == kFmtType;
}

std::size_t DataflashLog::type_size(char c)
{
    switch (c) {
    case 'b':
    case 'B':
    case 'M': return 1;
    case 'h':
    case 'H':
    case 'c':
    case 'C':
    case 'g': return 2;
    case 'i':
    case 'I':
    case 'e':
    case 'E':
    case 'L':
    case 'f':
    case 'n': return 4;
    case 'd':
    case 'q':
    case 'Q': return 8;
    case 'N': return 16;
    case 'Z':
    case 'a': return 64;
    default: return 0;
    }
}

double DataflashLog::value(const DataflashField &f, const std::uint8_t *payload)
{
    const std::uint8_t *p = payload + f.offset;
    switch (f.type) {
    case 'b':
    case 'M': return static_cast<std::int8_t>(*p);
    case 'B': return *p;
    case 'h': return load<std::int16_t>(p);
    case 'H': return load<std::uint16_t>(p);
    case 'i': return load<std::int32_t>(p);
    case 'I': return load<std::uint32_t>(p);
    case 'f': return load<float>(p);
    case 'd': return load<double>(p);
    case 'q': return static_cast<double>(load<std::int64_t>(p));
    case 'Q': return static_cast<double>(load<std::uint64_t>(p));
    case 'g': return half_to_double(load<std::uint16_t>(p));
    // DFReader's scales (FORMAT_TO_STRUCT): the integer times the factor.
    case 'c': return load<std::int16_t>(p) * 0.01;
    case 'C': return load<std::uint16_t>(p) * 0.01;
    case 'e': return load<std::int32_t>(p) * 0.01;
    case 'E': return load<std::uint32_t>(p) * 0.01;
    case 'L': return load<std::int32_t>(p) * 1.0e-7;
    default: return 0.0;
    }
}

double DataflashLog::array_value(const DataflashField &f, const std::uint8_t *payload, std::size_t i)
{
    return load<std::int16_t>(payload + f.offset + 2 * i);
}

std::string DataflashLog::text(const DataflashField &f, const std::uint8_t *payload)
{
    return cstring(payload + f.offset, type_size(f.type));
}

const DataflashField *DataflashFormat::field(const std::string &n) const
{
    for (const DataflashField &f : fields)
        if (f.name == n)
            return &f;
    return nullptr;
}

const DataflashFormat *DataflashLog::find(const std::string &n) const
{
    for (const auto &[type, f] : formats_)
        if (f.name == n)
            return &f;
    return nullptr;
}

const std::vector<std::uint64_t> &DataflashLog::messages(const DataflashFormat &f) const
{
    return messages_[f.type];
}

namespace {

// A format from its FMT fields, or an error naming the FMT's offset.
DataflashFormat make_format(std::uint8_t type, std::size_t length, const std::string &name, const std::string &format,
                            const std::string &columns, const std::string &file, std::uint64_t at)
{
    DataflashFormat f;
    f.type = type;
    f.name = name;
    f.format = format;
    f.length = length;
    f.defined_at = at;
    const std::vector<std::string> cols = split_columns(columns);
    if (cols.size() != format.size())
        fail_at(file, at, "FMT for " + name + " (type " + std::to_string(type) + "): " + std::to_string(format.size()) +
                              " format characters \"" + format + "\" but " + std::to_string(cols.size()) + " columns");
    std::size_t offset = 0;
    for (std::size_t i = 0; i < format.size(); ++i) {
        const std::size_t n = DataflashLog::type_size(format[i]);
        if (n == 0)
            fail_at(file, at, "FMT for " + name + ": format character '" + std::string(1, format[i]) +
                                  "' is no DataFlash type");
        f.fields.push_back({cols[i], format[i], offset, 0, 0});
        offset += n;
    }
    if (kHeader + offset != length)
        fail_at(file, at, "FMT for " + name + " (type " + std::to_string(type) + "): length " + std::to_string(length) +
                              ", its format \"" + format + "\" makes " + std::to_string(kHeader + offset));
    return f;
}

} // namespace

void DataflashLog::define(const std::uint8_t *p, std::uint64_t at)
{
    const std::uint8_t type = p[0];
    const std::size_t length = p[1];
    const std::string name = cstring(p + 2, 4), format = cstring(p + 6, 16), columns = cstring(p + 22, 64);
    DataflashFormat f = make_format(type, length, name, format, columns, name_, at);
    const auto old = formats_.find(type);
    if (old != formats_.end()) {
        if (old->second.format == f.format && old->second.name == f.name && old->second.length == f.length)
            return; // the same definition again (logs repeat them)
        if (type == kFmtType)
            fail_at(name_, at, "FMT redefines FMT itself as \"" + format + "\"");
        if (!messages_[type].empty())
            fail_at(name_, at, "FMT redefines type " + std::to_string(type) + " (" + old->second.name + " \"" +
                                   old->second.format + "\") after messages of it, as " + name + " \"" + format + "\"");
    }
    formats_[type] = std::move(f);
    by_type_[type] = &formats_[type];
}

void DataflashLog::define_units(const DataflashFormat &fmtu, const std::uint8_t *p, std::uint64_t at)
{
    const DataflashField *type = fmtu.field("FmtType"), *units = fmtu.field("UnitIds"), *mults = fmtu.field("MultIds");
    if (!type || !units)
        return;
    const auto it = formats_.find(static_cast<std::uint8_t>(whole_number(value(*type, p), 255, "FMTU FmtType", name_, at)));
    if (it == formats_.end())
        return;
    const std::string u = text(*units, p), m = mults ? text(*mults, p) : std::string();
    for (std::size_t i = 0; i < it->second.fields.size(); ++i) {
        it->second.fields[i].unit = i < u.size() ? u[i] : 0;
        it->second.fields[i].multiplier = i < m.size() ? m[i] : 0;
    }
}

char DataflashLog::id_char(double v, const char *what, std::uint64_t at) const
{
    // An int8 'b' field holding a character code (LogStructure.h: MULT and UNIT ids).
    if (!(v >= -128.0 && v <= 255.0) || v != std::floor(v))
        fail_at(name_, at, std::string(what) + " " + std::to_string(v) + ": no character code");
    return static_cast<char>(static_cast<int>(v));
}

void DataflashLog::note_skip(std::uint64_t from, std::uint64_t to)
{
    if (skipped_runs_++ == 0)
        first_skip_at_ = from;
    skipped_bytes_ += to - from;
}

void DataflashLog::finish()
{
    if (skipped_runs_ > 0)
        notes_.insert(notes_.begin(), name_ + ": " + std::to_string(skipped_bytes_) + " bytes in " +
                                          std::to_string(skipped_runs_) +
                                          " run(s) that start no message of a defined type skipped to the next "
                                          "message header (the first at offset " +
                                          std::to_string(first_skip_at_) + ")");
}

DataflashLog::DataflashLog(ByteSpan bytes, const std::string &name) : bytes_(bytes), name_(name)
{
    if (!is_dataflash(bytes.data, bytes.size))
        fail_at(name_, bytes.origin, "not a DataFlash log (its first bytes are not the message header A3 95 and the "
                                     "FMT type 128)");
    formats_[kFmtType] = make_format(kFmtType, kFmtLength, "FMT", kFmtFormat, kFmtColumns, name_, bytes.origin);
    by_type_[kFmtType] = &formats_[kFmtType];
    messages_.resize(256);
    const std::uint8_t *d = bytes.data;
    const std::size_t n = bytes.size;
    std::size_t pos = 0;
    bool skipping = false;
    std::size_t skip_from = 0;
    const DataflashFormat *fmtu = nullptr, *parm = nullptr, *mult = nullptr, *unit = nullptr;
    while (pos < n) {
        const bool header = n - pos >= kHeader && d[pos] == kHead1 && d[pos + 1] == kHead2;
        const DataflashFormat *fp = header ? by_type_[d[pos + 2]] : nullptr;
        if (!fp) {
            if (n - pos < kHeader && d[pos] == kHead1 && !skipping) {
                notes_.push_back(name_ + ": cut at offset " + std::to_string(bytes.origin + pos) + " (" +
                                 std::to_string(n - pos) + " bytes of a message header): read to the last whole message");
                break;
            }
            if (!skipping) {
                skipping = true;
                skip_from = pos;
            }
            ++pos;
            continue;
        }
        if (skipping) {
            note_skip(bytes.origin + skip_from, bytes.origin + pos);
            skipping = false;
        }
        const DataflashFormat &f = *fp;
        if (n - pos < f.length) {
            notes_.push_back(name_ + ": cut at offset " + std::to_string(bytes.origin + pos) + " (" + f.name +
                             ", a message of " + std::to_string(f.length) + " bytes, with " + std::to_string(n - pos) +
                             " left): read to the last whole message");
            break;
        }
        const std::uint8_t *p = d + pos + kHeader;
        const std::uint64_t at = bytes.origin + pos;
        const std::uint8_t type = f.type;
        if (type == kFmtType) {
            define(p, at);
            // Pointers into formats_ stay valid (a std::map), but a name
            // defined just now may be one of these.
            fmtu = find("FMTU"), parm = find("PARM"), mult = find("MULT"), unit = find("UNIT");
        } else {
            messages_[type].push_back(at + kHeader);
            if (&f == fmtu)
                define_units(f, p, at);
            else if (&f == parm) {
                const DataflashField *pn = f.field("Name"), *pv = f.field("Value"), *pt = f.field("TimeUS");
                if (pn && pv) {
                    const std::string key = text(*pn, p);
                    const double v = value(*pv, p);
                    const auto old = parameters_.find(key);
                    if (old == parameters_.end())
                        parameters_[key] = v;
                    else if (!(old->second == v)) // set again in flight
                        parameter_changes_.push_back(
                            {pt ? whole_number(value(*pt, p), 1.8e19, "PARM TimeUS", name_, at) : 0, key, v});
                }
            } else if (&f == mult) {
                const DataflashField *id = f.field("Id"), *m = f.field("Mult");
                if (id && m)
                    multipliers_[id_char(value(*id, p), "MULT Id", at)] = value(*m, p);
            } else if (&f == unit) {
                const DataflashField *id = f.field("Id"), *label = f.field("Label");
                if (id && label)
                    units_[id_char(value(*id, p), "UNIT Id", at)] = text(*label, p);
            }
        }
        pos += f.length;
    }
    if (skipping)
        note_skip(bytes.origin + skip_from, bytes.origin + pos);
    finish();
}

} // namespace gyrf::core::bag
