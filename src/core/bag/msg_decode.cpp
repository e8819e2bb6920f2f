#include "bag/msg_decode.hpp"

#include "util/error.hpp"

#include <cstring>
#include <algorithm>
#include <deque>
#include <map>
#include <set>

namespace gyrf::core::bag {

namespace {

using Path = std::vector<std::size_t>; // field indices from the root
constexpr std::int8_t kSlotStampSec = 6, kSlotStampNsec = 7, kSlotRos1Time = 8, kSlotSeq = 9;

int field_index(const MessageDef &def, const char *name)
{
    for (std::size_t i = 0; i < def.fields.size(); ++i)
        if (def.fields[i].name == name)
            return static_cast<int>(i);
    return -1;
}

// x, y, z: scalar numeric fields of a vector type; -1s when def is not one.
struct VectorFields {
    int x = -1, y = -1, z = -1;
    bool ok() const { return x >= 0; }
};

VectorFields vector_fields(const MessageDef &def)
{
    VectorFields v;
    const int ix = field_index(def, "x"), iy = field_index(def, "y"), iz = field_index(def, "z");
    if (ix < 0 || iy < 0 || iz < 0)
        return v;
    for (int i : {ix, iy, iz}) {
        const FieldDef &f = def.fields[static_cast<std::size_t>(i)];
        if (f.array != ArrayKind::scalar || !prim_is_number(f.prim))
            return v;
    }
    v.x = ix;
    v.y = iy;
    v.z = iz;
    return v;
}

const MessageDef *scalar_message(const MessageSchema &s, const MessageDef &def, int index)
{
    if (index < 0)
        return nullptr;
    const FieldDef &f = def.fields[static_cast<std::size_t>(index)];
    if (f.prim != Prim::message || f.array != ArrayKind::scalar)
        return nullptr;
    return s.find(f.type);
}

const MessageDef &def_at(const MessageSchema &s, const Path &path)
{
    const MessageDef *d = &s.root();
    for (std::size_t i : path)
        d = s.find(d->fields[i].type);
    return *d;
}

std::string path_text(const MessageSchema &s, const Path &path)
{
    std::string out;
    const MessageDef *d = &s.root();
    for (std::size_t i : path) {
        if (!out.empty())
            out += '.';
        out += d->fields[i].name;
        d = s.find(d->fields[i].type);
    }
    return out;
}

Path child(Path p, std::size_t i)
{
    p.push_back(i);
    return p;
}

// Turns the type tree into decoding programs. A nested message is inlined
// (its fields become the parent's steps) only on the paths to the fields read;
// every other nested type is one program of its own, shared by all its uses:
// a type used twice in each of 40 levels stays 40 programs, not 2^40 steps.
struct Compiler {
    const MessageSchema &schema;
    const std::map<Path, std::int8_t> &slots;
    WireFormat format;
    std::vector<std::vector<ImuDecoder::Op>> &programs;
    std::set<Path> on_slot_path; // every prefix of a slot's path
    std::map<std::string, std::int32_t> subs;

    Compiler(const MessageSchema &s, const std::map<Path, std::int8_t> &sl, WireFormat f,
             std::vector<std::vector<ImuDecoder::Op>> &p)
        : schema(s), slots(sl), format(f), programs(p)
    {
        for (const auto &[path, slot] : slots)
            for (std::size_t n = 1; n <= path.size(); ++n)
                on_slot_path.insert(Path(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(n)));
    }

    // rooted: path is from the root (the root's program and what it
    // inlines); a sub-program's paths are from its own type and never carry
    // a slot (a path {1, 2} inside an array's element type is not the
    // root's field {1, 2}).
    void inline_fields(const MessageDef &def, const Path &path, std::vector<ImuDecoder::Op> &out, int depth, bool rooted)
    {
        if (depth > kMaxDepth)
            fail(ErrorKind::bad_data, "definition of " + schema.root().name + ": types nested deeper than " +
                                          std::to_string(kMaxDepth) + " levels");
        // ROS 2 gives a message without fields one member on the wire,
        // "uint8 structure_needs_at_least_one_member" (rosidl_adapter's
        // conversion of .msg to IDL); ROS 1 writes nothing for it.
        if (def.fields.empty() && format == WireFormat::cdr)
            out.push_back({Prim::uint8, ArrayKind::scalar, 0, -1, -1});
        for (std::size_t i = 0; i < def.fields.size(); ++i) {
            const FieldDef &f = def.fields[i];
            const Path fp = child(path, i);
            if (f.prim == Prim::message && f.array == ArrayKind::scalar &&
                ((rooted && on_slot_path.count(fp)) || (flat_steps(f.type) <= 64 && out.size() < 4096))) {
                inline_fields(*schema.find(f.type), fp, out, depth + 1, rooted);
                continue;
            }
            ImuDecoder::Op op{f.prim, f.array, f.count, -1, -1};
            if (f.prim == Prim::message)
                op.sub = sub_program(f.type, depth + 1);
            else if (rooted && f.array == ArrayKind::scalar)
                if (const auto it = slots.find(fp); it != slots.end())
                    op.slot = it->second;
            out.push_back(op);
        }
    }
    // Steps a type takes inlined whole (saturating): small types (a
    // quaternion) are inlined so adjacent skips merge.
    std::map<std::string, std::uint64_t> flat;
    std::uint64_t flat_steps(const std::string &type)
    {
        if (const auto it = flat.find(type); it != flat.end())
            return it->second;
        std::uint64_t n = 0;
        for (const FieldDef &f : schema.find(type)->fields)
            // (an empty type counts one: a diamond of empty types would
            // otherwise count 0 and be inlined 2^depth times)
            n = std::min<std::uint64_t>(1u << 20, n + (f.prim == Prim::message && f.array == ArrayKind::scalar
                                                           ? std::max<std::uint64_t>(1, flat_steps(f.type)) : 1));
        flat[type] = n;
        return n;
    }
    std::int32_t sub_program(const std::string &type, int depth)
    {
        if (const auto it = subs.find(type); it != subs.end())
            return it->second;
        std::vector<ImuDecoder::Op> ops;
        inline_fields(*schema.find(type), Path{}, ops, depth, false);
        programs.push_back(std::move(ops));
        const auto index = static_cast<std::int32_t>(programs.size() - 1);
        subs[type] = index;
        return index;
    }
};

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b)
{
    std::uint64_t r;
    return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}

// The fewest bytes an op takes on the wire (a string or a sequence: its
// length word; a fixed array: its elements).
std::uint64_t op_min_size(const ImuDecoder::Op &op, const std::vector<std::uint64_t> &program_min)
{
    if (op.array == ArrayKind::dynamic || op.prim == Prim::string || op.prim == Prim::wstring)
        return 4;
    const std::uint64_t element =
        op.prim == Prim::message ? program_min[static_cast<std::size_t>(op.sub)] : static_cast<std::uint64_t>(prim_size(op.prim));
    return op.array == ArrayKind::fixed ? saturating_mul(element, op.count) : element;
}

// ---- decoding --------------------------------------------------------------

struct Cursor {
    const std::uint8_t *base; // alignment origin (the CDR payload's start)
    const std::uint8_t *p;
    const std::uint8_t *end;
    bool cdr;
    bool swap; // big-endian CDR
};

[[noreturn]] void truncated(const Cursor &c, std::size_t need)
{
    fail(ErrorKind::bad_data, "truncated message (needs " + std::to_string(need) + " bytes at byte " +
                                  std::to_string(c.p - c.base) + " of the payload, " + std::to_string(c.end - c.p) +
                                  " left)");
}

inline void align(Cursor &c, std::size_t size)
{
    if (!c.cdr || size <= 1)
        return;
    const std::size_t off = static_cast<std::size_t>(c.p - c.base);
    const std::size_t pad = (size - off % size) % size;
    if (pad > static_cast<std::size_t>(c.end - c.p))
        truncated(c, pad);
    c.p += pad;
}

inline void need(const Cursor &c, std::size_t n)
{
    if (n > static_cast<std::size_t>(c.end - c.p))
        truncated(c, n);
}

template <class T> inline T load(Cursor &c)
{
    T v;
    std::memcpy(&v, c.p, sizeof v);
    c.p += sizeof v;
    if (c.swap) {
        if constexpr (sizeof(T) == 2) {
            std::uint16_t u;
            std::memcpy(&u, &v, 2);
            u = __builtin_bswap16(u);
            std::memcpy(&v, &u, 2);
        } else if constexpr (sizeof(T) == 4) {
            std::uint32_t u;
            std::memcpy(&u, &v, 4);
            u = __builtin_bswap32(u);
            std::memcpy(&v, &u, 4);
        } else if constexpr (sizeof(T) == 8) {
            std::uint64_t u;
            std::memcpy(&u, &v, 8);
            u = __builtin_bswap64(u);
            std::memcpy(&v, &u, 8);
        }
    }
    return v;
}

std::uint32_t length(Cursor &c)
{
    align(c, 4);
    need(c, 4);
    return load<std::uint32_t>(c);
}

void skip_string(Cursor &c)
{
    const std::uint32_t n = length(c);
    need(c, n);
    c.p += n;
}

// A numeric primitive as double (the gyro and accelerometer slots).
double number(Cursor &c, Prim p)
{
    const std::size_t size = static_cast<std::size_t>(prim_size(p));
    align(c, size);
    need(c, size);
    switch (p) {
    case Prim::boolean:
    case Prim::uint8:
        return load<std::uint8_t>(c);
    case Prim::int8:
        return load<std::int8_t>(c);
    case Prim::int16:
        return load<std::int16_t>(c);
    case Prim::uint16:
        return load<std::uint16_t>(c);
    case Prim::int32:
        return load<std::int32_t>(c);
    case Prim::uint32:
        return load<std::uint32_t>(c);
    case Prim::int64:
        return static_cast<double>(load<std::int64_t>(c));
    case Prim::uint64:
        return static_cast<double>(load<std::uint64_t>(c));
    case Prim::float32:
        return load<float>(c);
    default:
        return load<double>(c);
    }
}

std::int64_t integer(Cursor &c, Prim p)
{
    const std::size_t size = static_cast<std::size_t>(prim_size(p));
    align(c, size);
    need(c, size);
    switch (p) {
    case Prim::int32:
        return load<std::int32_t>(c);
    case Prim::uint32:
        return load<std::uint32_t>(c);
    case Prim::int64:
        return load<std::int64_t>(c);
    case Prim::uint64:
        return static_cast<std::int64_t>(load<std::uint64_t>(c));
    case Prim::int16:
        return load<std::int16_t>(c);
    case Prim::uint16:
        return load<std::uint16_t>(c);
    default:
        return load<std::uint8_t>(c);
    }
}

void run(const ImuDecoder::Programs &programs, std::size_t index, Cursor &c, ImuValues &out, std::int64_t &sec,
         std::int64_t &nsec, int depth);

void elements(const ImuDecoder::Programs &programs, const ImuDecoder::Op &op, std::uint64_t n, Cursor &c,
              ImuValues &out, std::int64_t &sec, std::int64_t &nsec, int depth)
{
    if (op.prim == Prim::message) {
        // Every element takes at least its type's fewest bytes (never 0): a
        // count beyond what the bytes left can hold is corrupt, and the steps
        // per message stay within the payload's bytes times the depth.
        const std::uint64_t element = programs.min_size[static_cast<std::size_t>(op.sub)];
        if (element == 0)
            return; // a type of no bytes: its program is empty
        if (n > static_cast<std::uint64_t>(c.end - c.p) / element)
            fail(ErrorKind::bad_data, "truncated message (" + std::to_string(n) + " element(s) of " + std::to_string(element) +
                                          " bytes or more at byte " + std::to_string(c.p - c.base) + " of the payload, " +
                                          std::to_string(c.end - c.p) + " left)");
        for (std::uint64_t i = 0; i < n; ++i)
            run(programs, static_cast<std::size_t>(op.sub), c, out, sec, nsec, depth + 1);
        return;
    }
    if (op.prim == Prim::string) {
        if (n > static_cast<std::uint64_t>(c.end - c.p) / 4)
            truncated(c, static_cast<std::size_t>(n * 4 > SIZE_MAX ? SIZE_MAX : n * 4));
        for (std::uint64_t i = 0; i < n; ++i)
            skip_string(c);
        return;
    }
    if (op.prim == Prim::wstring)
        fail(ErrorKind::unsupported, "wstring fields are not supported");
    const std::size_t size = static_cast<std::size_t>(prim_size(op.prim));
    // ROS 1 time/duration are two 4-byte words: aligned to 4 in CDR terms (unused there).
    align(c, op.prim == Prim::time || op.prim == Prim::duration ? 4 : size);
    if (n > static_cast<std::uint64_t>(c.end - c.p) / size)
        truncated(c, static_cast<std::size_t>(n > SIZE_MAX / size ? SIZE_MAX : n * size));
    c.p += n * size;
}

void run(const ImuDecoder::Programs &programs, std::size_t index, Cursor &c, ImuValues &out, std::int64_t &sec,
         std::int64_t &nsec, int depth)
{
    if (depth > kMaxDepth)
        fail(ErrorKind::bad_data, "message nested deeper than " + std::to_string(kMaxDepth) + " levels");
    for (const ImuDecoder::Op &op : programs.ops[index]) {
        if (op.array == ArrayKind::scalar) {
            if (op.slot >= 0) {
                if (op.slot < kSlotStampSec) {
                    const double v = number(c, op.prim);
                    (op.slot < 3 ? out.gyro[op.slot] : out.accel[op.slot - 3]) = v;
                } else if (op.slot == kSlotRos1Time) {
                    need(c, 8);
                    sec = load<std::uint32_t>(c);
                    nsec = load<std::uint32_t>(c);
                } else if (op.slot == kSlotSeq) {
                    out.seq = static_cast<std::uint64_t>(integer(c, op.prim));
                } else {
                    (op.slot == kSlotStampSec ? sec : nsec) = integer(c, op.prim);
                }
            } else if (op.prim == Prim::string) {
                skip_string(c);
            } else {
                elements(programs, op, 1, c, out, sec, nsec, depth);
            }
            continue;
        }
        std::uint64_t n = op.count;
        if (op.array == ArrayKind::dynamic) {
            n = length(c);
            if (op.count != 0 && n > op.count)
                fail(ErrorKind::bad_data, "array of " + std::to_string(n) + " elements exceeds its bound " +
                                              std::to_string(op.count));
        }
        elements(programs, op, n, c, out, sec, nsec, depth);
    }
}

} // namespace

ImuDecoder::ImuDecoder(const MessageSchema &schema, WireFormat format, const std::string &field) : format_(format)
{
    const MessageDef &root = schema.root();
    // The parent of the gyro vector and the gyro field's index in it.
    Path parent;
    int gyro = -1;
    if (field.empty()) {
        // Breadth-first over paths, each type expanded once: a type met again
        // deeper cannot hold an earlier match (its first, shallower use was
        // searched), and a type used twice at every level stays linear.
        std::deque<Path> queue{Path{}};
        std::set<const MessageDef *> expanded;
        while (!queue.empty() && gyro < 0) {
            const Path p = queue.front();
            queue.pop_front();
            const MessageDef &def = def_at(schema, p);
            if (!expanded.insert(&def).second)
                continue;
            const int av = field_index(def, "angular_velocity");
            if (const MessageDef *v = scalar_message(schema, def, av); v && vector_fields(*v).ok()) {
                parent = p;
                gyro = av;
                break;
            }
            for (std::size_t i = 0; i < def.fields.size(); ++i)
                if (scalar_message(schema, def, static_cast<int>(i)))
                    queue.push_back(child(p, i));
        }
        if (gyro < 0) {
            const int vec = field_index(root, "vector");
            if (const MessageDef *v = scalar_message(schema, root, vec); v && vector_fields(*v).ok())
                gyro = vec;
        }
        if (gyro < 0)
            fail(ErrorKind::bad_data, "type " + root.name +
                                          " holds no angular_velocity vector (nor is it a Vector3Stamped); name the "
                                          "gyro's field with --field");
    } else {
        Path p;
        std::size_t start = 0;
        while (start <= field.size()) {
            const std::size_t dot = std::min(field.find('.', start), field.size());
            const std::string name = field.substr(start, dot - start);
            const MessageDef &def = def_at(schema, p);
            const int i = field_index(def, name.c_str());
            if (i < 0 || !scalar_message(schema, def, i))
                fail(ErrorKind::bad_data, "type " + root.name + " has no message field \"" + field.substr(0, dot) + "\"" +
                                              (i >= 0 ? " (it is not a message, or is an array)" : ""));
            p.push_back(static_cast<std::size_t>(i));
            start = dot + 1;
        }
        const MessageDef &target = def_at(schema, p);
        if (vector_fields(target).ok()) {
            gyro = static_cast<int>(p.back());
            p.pop_back();
            parent = p;
        } else {
            const int av = field_index(target, "angular_velocity");
            const MessageDef *v = scalar_message(schema, target, av);
            if (!v || !vector_fields(*v).ok())
                fail(ErrorKind::bad_data, "field \"" + field + "\" of " + root.name +
                                              " is neither a vector (x, y, z) nor holds an angular_velocity vector");
            parent = p;
            gyro = av;
        }
    }

    std::map<Path, std::int8_t> slots;
    const MessageDef &pdef = def_at(schema, parent);
    auto add_vector = [&](int index, std::int8_t first) {
        const Path vp = child(parent, static_cast<std::size_t>(index));
        const VectorFields v = vector_fields(def_at(schema, vp));
        slots[child(vp, static_cast<std::size_t>(v.x))] = first;
        slots[child(vp, static_cast<std::size_t>(v.y))] = static_cast<std::int8_t>(first + 1);
        slots[child(vp, static_cast<std::size_t>(v.z))] = static_cast<std::int8_t>(first + 2);
        return path_text(schema, vp);
    };
    gyro_path_ = add_vector(gyro, 0);
    const int acc = field_index(pdef, "linear_acceleration");
    if (const MessageDef *v = scalar_message(schema, pdef, acc); acc != gyro && v && vector_fields(*v).ok()) {
        accel_path_ = add_vector(acc, 3);
        has_accel_ = true;
    }
    // The stamp: the header of the parent or of its nearest ancestor.
    for (Path p = parent;; p.pop_back()) {
        const MessageDef &def = def_at(schema, p);
        const int h = field_index(def, "header");
        if (const MessageDef *hdr = scalar_message(schema, def, h)) {
            const int st = field_index(*hdr, "stamp");
            const Path sp = child(child(p, static_cast<std::size_t>(h)), static_cast<std::size_t>(st < 0 ? 0 : st));
            if (st >= 0 && hdr->fields[static_cast<std::size_t>(st)].prim == Prim::time &&
                hdr->fields[static_cast<std::size_t>(st)].array == ArrayKind::scalar) {
                slots[sp] = kSlotRos1Time;
                has_stamp_ = true;
            } else if (const MessageDef *t = scalar_message(schema, *hdr, st)) {
                int s = field_index(*t, "sec");
                if (s < 0)
                    s = field_index(*t, "secs");
                int ns = field_index(*t, "nanosec");
                if (ns < 0)
                    ns = field_index(*t, "nsec");
                if (ns < 0)
                    ns = field_index(*t, "nsecs");
                auto is_int = [&](int i) {
                    if (i < 0)
                        return false;
                    const FieldDef &f = t->fields[static_cast<std::size_t>(i)];
                    return f.array == ArrayKind::scalar && prim_is_number(f.prim) && f.prim != Prim::float32 &&
                           f.prim != Prim::float64;
                };
                if (is_int(s) && is_int(ns)) {
                    slots[child(sp, static_cast<std::size_t>(s))] = kSlotStampSec;
                    slots[child(sp, static_cast<std::size_t>(ns))] = kSlotStampNsec;
                    has_stamp_ = true;
                }
            }
            if (has_stamp_) {
                stamp_path_ = path_text(schema, sp);
                // The header's message counter (ROS 1's std_msgs/Header
                // has uint32 seq; ROS 2's has none): it tells samples lost
                // in transport from stalls of the sensor.
                const int q = field_index(*hdr, "seq");
                if (q >= 0) {
                    const FieldDef &f = hdr->fields[static_cast<std::size_t>(q)];
                    if (f.array == ArrayKind::scalar && prim_is_number(f.prim) && f.prim != Prim::float32 &&
                        f.prim != Prim::float64) {
                        slots[child(child(p, static_cast<std::size_t>(h)), static_cast<std::size_t>(q))] = kSlotSeq;
                        has_seq_ = true;
                    }
                }
                break;
            }
        }
        if (p.empty())
            break;
    }

    programs_.ops.emplace_back();
    // No header.seq: a vendor type's own message counter, an integer field
    // of the reading's message or an ancestor, by the names drivers give it.
    if (!has_seq_)
        for (Path p = parent;; p.pop_back()) {
            const MessageDef &def = def_at(schema, p);
            for (const char *name : {"seq", "sequence", "sequence_number", "seq_num", "packet_counter",
                                     "packet_count", "frame_counter", "sample_counter"}) {
                const int q = field_index(def, name);
                if (q < 0)
                    continue;
                const FieldDef &f = def.fields[static_cast<std::size_t>(q)];
                if (f.array == ArrayKind::scalar && prim_is_number(f.prim) && f.prim != Prim::float32 &&
                    f.prim != Prim::float64) {
                    slots[child(p, static_cast<std::size_t>(q))] = kSlotSeq;
                    has_seq_ = true;
                    break;
                }
            }
            if (has_seq_ || p.empty())
                break;
        }
    Compiler comp(schema, slots, format, programs_.ops);
    std::vector<Op> root_ops;
    comp.inline_fields(root, Path{}, root_ops, 0, true);
    // Nothing after the last field read matters: stop there.
    std::size_t last = 0;
    for (std::size_t i = 0; i < root_ops.size(); ++i)
        if (root_ops[i].slot >= 0)
            last = i + 1;
    root_ops.resize(last);
    for (const Op &op : root_ops)
        if (op.prim == Prim::wstring)
            fail(ErrorKind::unsupported, "type " + root.name + ": a wstring field precedes the IMU fields (not supported)");
    programs_.ops[0] = std::move(root_ops);
    // Each program's fewest bytes. A sub-program is stored before the
    // programs that use it, so in index order every sub-program's size is
    // known before its users' (the root, [0], is done last).
    std::vector<std::uint64_t> &min = programs_.min_size;
    min.assign(programs_.ops.size(), 0);
    auto program_min = [&](std::size_t i) {
        std::uint64_t total = 0;
        for (const Op &op : programs_.ops[i])
            total = std::min(UINT64_MAX - 1, total + std::min(op_min_size(op, min), UINT64_MAX / 2));
        return total;
    };
    for (std::size_t i = 1; i < programs_.ops.size(); ++i)
        min[i] = program_min(i);
    // Steps of no bytes (an empty ROS 1 type, a fixed array of length 0) read
    // nothing and hold no slot: dropped, so no step is free of bytes and an
    // array of a million empty types costs nothing.
    for (auto &program : programs_.ops)
        program.erase(std::remove_if(program.begin(), program.end(),
                                     [&](const Op &op) { return op.slot < 0 && op_min_size(op, min) == 0; }),
                      program.end());
    for (auto &program : programs_.ops)
        merge_skips(program);
    min[0] = program_min(0);
}

// Adjacent skipped numbers of one size (a quaternion and the covariance
// after it) become one skip: after the first is aligned, so is every next
// one in CDR, and ROS 1 has no alignment. Fewer steps per message.
void ImuDecoder::merge_skips(std::vector<Op> &program)
{
    auto skippable = [](const Op &op) {
        return op.slot < 0 && op.array != ArrayKind::dynamic && prim_is_number(op.prim);
    };
    std::vector<Op> out;
    for (const Op &op : program) {
        if (!out.empty() && skippable(out.back()) && skippable(op) && prim_size(out.back().prim) == prim_size(op.prim)) {
            Op &last = out.back();
            const std::uint32_t a = last.array == ArrayKind::scalar ? 1 : last.count;
            const std::uint32_t b = op.array == ArrayKind::scalar ? 1 : op.count;
            if (a <= UINT32_MAX - b) {
                last.array = ArrayKind::fixed;
                last.count = a + b;
                continue;
            }
        }
        out.push_back(op);
    }
    program = std::move(out);
}

void ImuDecoder::decode(const std::uint8_t *data, std::size_t size, ImuValues &out) const
{
    Cursor c{data, data, data + size, format_ == WireFormat::cdr, false};
    if (c.cdr) {
        // Encapsulation: 2 bytes of kind (big-endian), 2 of options.
        if (size < 4)
            fail(ErrorKind::bad_data, "CDR payload of " + std::to_string(size) + " bytes has no encapsulation header");
        const unsigned kind = static_cast<unsigned>(data[0]) << 8 | data[1];
        if (kind > 1) {
            char hex[8];
            std::snprintf(hex, sizeof hex, "0x%04x", kind);
            fail(ErrorKind::unsupported, std::string("CDR encapsulation ") + hex +
                                             " (only plain CDR, 0x0000 big- and 0x0001 little-endian, is supported)");
        }
        c.swap = kind == 0;
        c.base = c.p = data + 4;
    }
    std::int64_t sec = 0, nsec = 0;
    out.accel[0] = out.accel[1] = out.accel[2] = 0.0;
    out.seq = 0;
    run(programs_, 0, c, out, sec, nsec, 0);
    std::int64_t ns;
    if (__builtin_mul_overflow(sec, std::int64_t{1000000000}, &ns) || __builtin_add_overflow(ns, nsec, &ns))
        fail(ErrorKind::bad_data, "header stamp " + std::to_string(sec) + " s + " + std::to_string(nsec) +
                                      " ns is beyond the ns range of int64");
    out.stamp_ns = ns;
}

} // namespace gyrf::core::bag
