#include "bag/ulog.hpp"

#include "util/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace gyrf::core::bag {

namespace {

constexpr std::uint8_t kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr int kMaxNesting = 16; // deeper than any PX4 message; a loop of formats stops here

struct BasicType {
    const char *name;
    UlogType type;
};
constexpr BasicType kBasicTypes[] = {
    {"int8_t", UlogType::int8},     {"uint8_t", UlogType::uint8},   {"int16_t", UlogType::int16},
    {"uint16_t", UlogType::uint16}, {"int32_t", UlogType::int32},   {"uint32_t", UlogType::uint32},
    {"int64_t", UlogType::int64},   {"uint64_t", UlogType::uint64}, {"float", UlogType::float32},
    {"double", UlogType::float64},  {"bool", UlogType::boolean},    {"char", UlogType::character},
};

const BasicType *basic_type(const std::string &name)
{
    for (const BasicType &b : kBasicTypes)
        if (name == b.name)
            return &b;
    return nullptr;
}

// "float[3]" -> ("float", 3, array); "float" -> ("float", 1, not array);
// "char[0]" -> ("char", 0, array). false: not a type.
bool split_array(const std::string &t, std::string &base, std::size_t &count, bool &array)
{
    const std::size_t open = t.find('[');
    if (open == std::string::npos) {
        base = t;
        count = 1;
        array = false;
        return !t.empty();
    }
    if (t.back() != ']' || open == 0 || open + 2 > t.size() - 1)
        return false;
    base = t.substr(0, open);
    const std::string digits = t.substr(open + 1, t.size() - open - 2);
    if (digits.empty() || digits.size() > 6 || !std::all_of(digits.begin(), digits.end(), ::isdigit))
        return false;
    count = static_cast<std::size_t>(std::stoul(digits));
    array = true;
    return true;
}

std::string trim(const std::string &s)
{
    std::size_t a = 0, b = s.size();
    while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\n' || s[a] == '\r'))
        ++a;
    while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\n' || s[b - 1] == '\r' || s[b - 1] == '\0'))
        --b;
    return s.substr(a, b - a);
}

} // namespace

bool is_ulog(const std::uint8_t *head, std::size_t n) { return n >= 7 && std::memcmp(head, kMagic, 7) == 0; }

std::size_t UlogLog::type_size(UlogType t)
{
    switch (t) {
    case UlogType::int8:
    case UlogType::uint8:
    case UlogType::boolean:
    case UlogType::character: return 1;
    case UlogType::int16:
    case UlogType::uint16: return 2;
    case UlogType::int32:
    case UlogType::uint32:
    case UlogType::float32: return 4;
    default: return 8;
    }
}

double UlogLog::value(const UlogField &f, const std::uint8_t *p) { return value_of(f.type, p + f.offset); }

double UlogLog::value_of(UlogType t, const std::uint8_t *p)
{
    switch (t) {
    case UlogType::int8: return static_cast<std::int8_t>(*p);
    case UlogType::uint8:
    case UlogType::boolean:
    case UlogType::character: return *p;
    case UlogType::int16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case UlogType::uint16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case UlogType::int32: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case UlogType::uint32: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case UlogType::int64: { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
    case UlogType::uint64: { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
    case UlogType::float32: { float v; std::memcpy(&v, p, 4); return v; }
    case UlogType::float64: { double v; std::memcpy(&v, p, 8); return v; }
    }
    return 0.0;
}

const UlogField *UlogFormat::field(const std::string &n) const
{
    for (const UlogField &f : fields)
        if (f.name == n)
            return &f;
    return nullptr;
}

UlogLog::UlogLog(ByteSpan bytes, const std::string &name) : bytes_(bytes), name_(name)
{
    ByteReader r(bytes, &name_);
    if (bytes.size < 16 || !is_ulog(bytes.data, bytes.size))
        fail_at(name_, bytes.origin, "not a ULog file (its first bytes are not \"ULog\" 01 12 35)");
    r.le<std::uint64_t>("magic"); // the magic and the version byte
    version_ = bytes.data[7];
    start_us_ = r.u64("header timestamp");
    last_us_ = start_us_;
    std::uint64_t until = bytes.origin + bytes.size;
    // The flag bits, when present, are the first message.
    if (r.left() >= 3 && r.here()[2] == 'B') {
        const std::uint64_t at = r.offset();
        const std::uint16_t size = r.u16("message size");
        r.u8("message type");
        r.need(size, "flag bits message");
        if (size < 40)
            fail_at(name_, at, "flag bits message of " + std::to_string(size) + " bytes (40 expected)");
        const std::uint8_t *p = r.here();
        const std::uint8_t *incompat = p + 8;
        if (incompat[0] & ~1u)
            fail_at(name_, at, "unknown incompatible flag bits (" + std::to_string(incompat[0]) + "): cannot be read");
        for (int i = 1; i < 8; ++i)
            if (incompat[i])
                fail_at(name_, at, "unknown incompatible flag bits in byte " + std::to_string(i) + ": cannot be read");
        appended_ = (incompat[0] & 1u) != 0;
        for (int i = 0; i < 3; ++i) {
            std::uint64_t o;
            std::memcpy(&o, p + 16 + 8 * i, 8);
            if (o != 0)
                appended_offsets_.push_back(o);
        }
        r.skip(size, "flag bits");
    }
    if (appended_ && !appended_offsets_.empty()) {
        // pyulog's reading (core.py, ULog._load_file): the data up to each
        // appended offset (a message crossing it is not read), then from it.
        std::vector<std::uint64_t> offs = appended_offsets_;
        for (std::uint64_t o : offs) {
            if (o < r.offset() || o > bytes.origin + bytes.size)
                fail_at(name_, o, "appended data offset outside the file");
            read_data(r, o);
            r.seek(static_cast<std::size_t>(o - bytes.origin));
        }
    }
    read_data(r, until);
    for (const auto &[type, count] : unknown_types_)
        notes_.push_back(name_ + ": " + std::to_string(count) + " messages of unknown type " +
                         (type >= 32 && type < 127 ? std::string("'") + type + "'" : std::to_string(static_cast<int>(type))) +
                         " skipped by their declared sizes");
}

const UlogSubscription *UlogLog::find(const std::string &n, std::uint8_t multi_id) const
{
    for (const UlogSubscription &s : subscriptions_)
        if (s.name == n && s.multi_id == multi_id)
            return &s;
    return nullptr;
}

const std::vector<UlogMessage> &UlogLog::messages(const UlogSubscription &s) const
{
    return messages_[static_cast<std::size_t>(&s - subscriptions_.data())];
}

void UlogLog::key_value(const std::uint8_t *p, std::size_t n, std::uint64_t at, std::string &key, std::string &type,
                        std::string &text, double &number)
{
    if (n < 1 || static_cast<std::size_t>(p[0]) + 1 > n)
        fail_at(name_, at, "key longer than its message");
    const std::string k(reinterpret_cast<const char *>(p + 1), p[0]);
    const std::size_t space = k.find(' ');
    if (space == std::string::npos)
        fail_at(name_, at, "key \"" + k + "\" without its type");
    type = k.substr(0, space);
    key = k.substr(space + 1);
    const std::uint8_t *v = p + 1 + p[0];
    const std::size_t vn = n - 1 - p[0];
    std::string base;
    std::size_t count = 0;
    bool array = false;
    number = NAN;
    text.clear();
    if (!split_array(type, base, count, array) || !basic_type(base))
        fail_at(name_, at, "key \"" + k + "\": unknown type");
    const UlogType t = basic_type(base)->type;
    if (t == UlogType::character) {
        text.assign(reinterpret_cast<const char *>(v), vn);
        return;
    }
    if (!array && vn >= type_size(t)) {
        number = value(UlogField{"", t, 0}, v);
        // The same in every locale (util/number_text.hpp), as the files are.
        text = t == UlogType::float32 || t == UlogType::float64 ? general(number, 9) : fixed(number, 0);
    }
}

void UlogLog::parse_format(ByteReader &r, std::size_t n)
{
    const std::string text(reinterpret_cast<const char *>(r.here()), n);
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos || colon == 0)
        fail_at(name_, r.offset(), "format \"" + text.substr(0, 60) + "\" without its name");
    format_text_[text.substr(0, colon)] = {text.substr(colon + 1), r.offset() - 3};
}

namespace {

struct Flattener {
    const std::map<std::string, std::pair<std::string, std::uint64_t>> &texts;
    const std::string &file;
    std::uint64_t at;
    std::vector<UlogField> out;
    std::size_t offset = 0;

    void flatten(const std::string &type_name, const std::string &prefix, int depth)
    {
        if (depth > kMaxNesting)
            fail_at(file, at, "format " + type_name + " nests deeper than " + std::to_string(kMaxNesting) + " levels");
        const auto it = texts.find(type_name);
        if (it == texts.end())
            fail_at(file, at, "format names type \"" + type_name + "\", never defined");
        std::size_t start = 0;
        const std::string &body = it->second.first;
        while (start < body.size()) {
            std::size_t end = body.find(';', start);
            if (end == std::string::npos)
                end = body.size();
            const std::string decl = trim(body.substr(start, end - start));
            start = end + 1;
            if (decl.empty())
                continue;
            const std::size_t space = decl.find(' ');
            if (space == std::string::npos)
                fail_at(file, at, "format " + type_name + ": field \"" + decl + "\" without a name");
            std::string base;
            std::size_t count = 0;
            bool array = false;
            if (!split_array(decl.substr(0, space), base, count, array))
                fail_at(file, at, "format " + type_name + ": bad type in \"" + decl + "\"");
            const std::string field = trim(decl.substr(space + 1));
            for (std::size_t i = 0; i < count; ++i) {
                const std::string name = prefix + field + (array ? "[" + std::to_string(i) + "]" : "");
                if (const BasicType *b = basic_type(base)) {
                    out.push_back({name, b->type, offset});
                    offset += UlogLog::type_size(b->type);
                } else {
                    flatten(base, name + ".", depth + 1);
                }
            }
        }
    }
};

} // namespace

void UlogLog::read_data(ByteReader &r, std::uint64_t until)
{
    while (true) {
        if (r.left() == 0)
            return;
        const std::uint64_t at = r.offset();
        if (r.left() < 3) {
            if (until >= bytes_.origin + bytes_.size)
                notes_.push_back(name_ + ": cut at offset " + std::to_string(at) + " (" + std::to_string(r.left()) +
                                 " bytes of a message header): read to the last whole message");
            return;
        }
        std::uint16_t size;
        std::memcpy(&size, r.here(), 2);
        const char type = static_cast<char>(r.here()[2]);
        if (r.left() < 3u + size) {
            if (until >= bytes_.origin + bytes_.size)
                notes_.push_back(name_ + ": cut at offset " + std::to_string(at) + " (a message of " +
                                 std::to_string(size) + " bytes with " + std::to_string(r.left() - 3) +
                                 " left): read to the last whole message");
            return;
        }
        if (at + 3 + size > until)
            return; // crosses an appended offset: the data goes on there
        r.skip(3, "message header");
        const std::uint8_t *p = r.here();
        switch (type) {
        case 'F': parse_format(r, size); break;
        case 'I':
        case 'M':
        case 'P':
        case 'Q': {
            std::size_t skip = type == 'M' || type == 'Q' ? 1 : 0;
            if (size < skip + 1)
                fail_at(name_, at, std::string("'") + type + "' message too short");
            std::string key, vtype, text;
            double number = NAN;
            key_value(p + skip, size - skip, at, key, vtype, text, number);
            if (type == 'I' || (type == 'M' && !info_.count(key)))
                info_[key] = text;
            else if (type == 'P') {
                if (subscriptions_.empty())
                    parameters_[key] = number;
                else
                    parameter_changes_.push_back({last_us_, key, number});
            }
            break;
        }
        case 'A': {
            if (size < 4)
                fail_at(name_, at, "subscription message too short");
            UlogSubscription s;
            s.multi_id = p[0];
            std::memcpy(&s.msg_id, p + 1, 2);
            s.name = trim(std::string(reinterpret_cast<const char *>(p + 3), size - 3));
            if (!formats_.count(s.name) && format_text_.count(s.name))
                resolve_formats();
            const auto f = formats_.find(s.name);
            if (f == formats_.end())
                fail_at(name_, at, "subscription to \"" + s.name + "\", a format never defined");
            s.format = &f->second;
            s.timestamp = s.format->field("timestamp");
            if (by_msg_id_.count(s.msg_id))
                fail_at(name_, at, "a second subscription with msg_id " + std::to_string(s.msg_id));
            by_msg_id_[s.msg_id] = subscriptions_.size();
            subscriptions_.push_back(s);
            messages_.emplace_back();
            break;
        }
        case 'R': {
            if (size < 2)
                fail_at(name_, at, "unsubscription message too short");
            std::uint16_t id;
            std::memcpy(&id, p, 2);
            by_msg_id_.erase(id); // its msg_id may be reused by a later subscription
            break;
        }
        case 'D': {
            if (size < 2)
                fail_at(name_, at, "data message too short");
            std::uint16_t id;
            std::memcpy(&id, p, 2);
            const auto it = by_msg_id_.find(id);
            if (it == by_msg_id_.end())
                fail_at(name_, at, "data for msg_id " + std::to_string(id) + ", never subscribed");
            UlogSubscription &s = subscriptions_[it->second];
            const std::size_t n = size - 2u;
            if (n < s.format->size || n > s.format->full_size)
                fail_at(name_, at, s.name + " data of " + std::to_string(n) + " bytes (its format has " +
                                       std::to_string(s.format->size) + ")");
            messages_[it->second].push_back({at + 5, static_cast<std::uint32_t>(n)});
            if (const UlogField *ts = s.timestamp) {
                const auto t = static_cast<std::uint64_t>(value(*ts, p + 2));
                if (s.messages == 0)
                    s.first_us = t;
                s.last_us = t;
                last_us_ = std::max(last_us_, t);
            }
            ++s.messages;
            break;
        }
        case 'L':
        case 'C': {
            const std::size_t head = type == 'L' ? 9 : 11;
            if (size < head)
                fail_at(name_, at, "logged text message too short");
            std::uint64_t t;
            std::memcpy(&t, p + head - 8, 8);
            logged_.push_back({t, p[0], std::string(reinterpret_cast<const char *>(p + head), size - head)});
            break;
        }
        case 'O': {
            if (size < 2)
                fail_at(name_, at, "dropout message too short");
            std::uint16_t ms;
            std::memcpy(&ms, p, 2);
            dropouts_.push_back({last_us_, ms, at});
            break;
        }
        case 'S':
        case 'B': break; // sync; flag bits only count as the first message
        default: ++unknown_types_[type]; break;
        }
        r.skip(size, "message");
    }
}

void UlogLog::resolve_formats()
{
    // Only those not resolved yet: subscriptions point at the resolved ones.
    for (const auto &[fname, text] : format_text_) {
        if (formats_.count(fname))
            continue;
        Flattener f{format_text_, name_, text.second, {}, 0};
        f.flatten(fname, "", 0);
        UlogFormat fmt;
        fmt.name = fname;
        fmt.full_size = f.offset;
        fmt.fields = std::move(f.out);
        while (!fmt.fields.empty() && fmt.fields.back().name.rfind("_padding", 0) == 0)
            fmt.fields.pop_back();
        fmt.size = fmt.fields.empty() ? 0 : fmt.fields.back().offset + type_size(fmt.fields.back().type);
        formats_[fname] = std::move(fmt);
    }
}

} // namespace gyrf::core::bag
