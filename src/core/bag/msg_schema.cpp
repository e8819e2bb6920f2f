#include "bag/msg_schema.hpp"

#include "util/error.hpp"

#include <cctype>
#include <sstream>

namespace gyrf::core::bag {

namespace {

struct PrimName {
    const char *name;
    Prim prim;
};
// "byte" and "char" are one byte in both ROS versions (signedness differs; it
// does not matter for reading past them).
constexpr PrimName kPrims[] = {
    {"bool", Prim::boolean},   {"byte", Prim::uint8},     {"char", Prim::uint8},     {"int8", Prim::int8},
    {"uint8", Prim::uint8},    {"int16", Prim::int16},    {"uint16", Prim::uint16},  {"int32", Prim::int32},
    {"uint32", Prim::uint32},  {"int64", Prim::int64},    {"uint64", Prim::uint64},  {"float32", Prim::float32},
    {"float64", Prim::float64}, {"string", Prim::string}, {"wstring", Prim::wstring}, {"time", Prim::time},
    {"duration", Prim::duration},
};

bool find_prim(const std::string &name, Prim &out)
{
    for (const PrimName &p : kPrims)
        if (name == p.name) {
            out = p.prim;
            return true;
        }
    return false;
}

std::string trim(const std::string &s)
{
    std::size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a])))
        ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1])))
        --b;
    return s.substr(a, b - a);
}

std::string package_of(const std::string &type)
{
    const auto slash = type.find('/');
    return slash == std::string::npos ? std::string() : type.substr(0, slash);
}

[[noreturn]] void bad_line(const std::string &root, std::size_t line, const std::string &what)
{
    fail(ErrorKind::bad_data, "definition of " + root + ", line " + std::to_string(line) + ": " + what);
}

std::uint32_t parse_count(const std::string &digits, const std::string &root, std::size_t line)
{
    if (digits.empty() || digits.size() > 9)
        bad_line(root, line, "bad array length \"" + digits + "\"");
    std::uint32_t v = 0;
    for (char c : digits) {
        if (!std::isdigit(static_cast<unsigned char>(c)))
            bad_line(root, line, "bad array length \"" + digits + "\"");
        v = v * 10 + static_cast<std::uint32_t>(c - '0');
    }
    return v;
}

} // namespace

int prim_size(Prim p)
{
    switch (p) {
    case Prim::boolean:
    case Prim::int8:
    case Prim::uint8:
        return 1;
    case Prim::int16:
    case Prim::uint16:
        return 2;
    case Prim::int32:
    case Prim::uint32:
    case Prim::float32:
        return 4;
    case Prim::int64:
    case Prim::uint64:
    case Prim::float64:
    case Prim::time:
    case Prim::duration:
        return 8;
    default:
        return 0;
    }
}

bool prim_is_number(Prim p)
{
    return p != Prim::message && p != Prim::string && p != Prim::wstring && p != Prim::time && p != Prim::duration;
}

std::string normalize_type_name(const std::string &name)
{
    const auto first = name.find('/');
    if (first == std::string::npos)
        return name;
    const auto second = name.find('/', first + 1);
    if (second == std::string::npos)
        return name;
    return name.substr(0, first) + name.substr(second); // drop the "msg" level
}

MessageSchema::MessageSchema(const std::string &root_type, const std::string &text) : root_(normalize_type_name(root_type))
{
    if (text.size() > kMaxDefinitionBytes)
        fail(ErrorKind::bad_data, "definition of " + root_ + ": " + std::to_string(text.size()) +
                                      " bytes of text (the limit is " + std::to_string(kMaxDefinitionBytes) + ")");
    std::size_t fields = 0;
    std::istringstream in(text);
    std::string raw;
    std::string current = root_;
    types_[current].name = current;
    std::size_t line_no = 0;
    while (std::getline(in, raw)) {
        ++line_no;
        std::string line = raw;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#')
            continue;
        if (t.find_first_not_of('=') == std::string::npos && t.size() >= 3)
            continue; // a section separator
        if (t.compare(0, 4, "MSG:") == 0) {
            current = normalize_type_name(trim(t.substr(4)));
            types_[current].name = current;
            if (types_.size() > kMaxTypes)
                bad_line(root_, line_no, "more than " + std::to_string(kMaxTypes) + " types in one definition");
            continue;
        }
        // TYPE NAME [DEFAULT] or TYPE NAME=VALUE (a constant: takes no bytes).
        std::size_t i = 0;
        while (i < t.size() && !std::isspace(static_cast<unsigned char>(t[i])))
            ++i;
        std::string type = t.substr(0, i);
        std::string rest = trim(t.substr(i));
        std::size_t j = 0;
        while (j < rest.size() && !std::isspace(static_cast<unsigned char>(rest[j])) && rest[j] != '=' && rest[j] != '#')
            ++j;
        std::string name = rest.substr(0, j);
        const std::string after = trim(rest.substr(j));
        if (type.empty() || name.empty())
            bad_line(root_, line_no, "expected \"TYPE NAME\", got \"" + t + "\"");
        if (!after.empty() && after[0] == '=')
            continue; // a constant
        FieldDef f;
        f.name = name;
        if (const auto br = type.find('['); br != std::string::npos) {
            if (type.back() != ']')
                bad_line(root_, line_no, "bad array type \"" + type + "\"");
            const std::string inside = type.substr(br + 1, type.size() - br - 2);
            type = type.substr(0, br);
            if (inside.empty()) {
                f.array = ArrayKind::dynamic;
            } else if (inside.compare(0, 2, "<=") == 0) {
                f.array = ArrayKind::dynamic;
                f.count = parse_count(inside.substr(2), root_, line_no);
            } else {
                f.array = ArrayKind::fixed;
                f.count = parse_count(inside, root_, line_no);
            }
        }
        if (const auto le = type.find("<="); le != std::string::npos)
            type = type.substr(0, le); // bounded string: the bound does not change the wire form
        Prim p;
        if (find_prim(type, p)) {
            f.prim = p;
            f.type = type;
        } else {
            f.prim = Prim::message;
            if (type == "Header")
                f.type = "std_msgs/Header";
            else if (type.find('/') == std::string::npos)
                f.type = package_of(current) + "/" + type;
            else
                f.type = normalize_type_name(type);
        }
        if (++fields > kMaxFields)
            bad_line(root_, line_no, "more than " + std::to_string(kMaxFields) + " fields in one definition");
        types_[current].fields.push_back(std::move(f));
    }
    for (const auto &[name, def] : types_)
        for (const FieldDef &f : def.fields)
            if (f.prim == Prim::message && types_.find(f.type) == types_.end())
                fail(ErrorKind::bad_data, "definition of " + root_ + ": type " + f.type + " (field " + name + "." + f.name +
                                              ") is used but not defined");
    // ROS types cannot contain themselves; a corrupt definition that does
    // would make every walk over the type endless. An iterative depth-first
    // walk from the root (an explicit stack: a chain of thousands of types
    // must not overflow the call stack) finds a cycle and the nesting depth.
    struct Frame {
        const MessageDef *def;
        std::size_t next_field;
    };
    std::map<const MessageDef *, int> state; // 1: on the current path, 2: done
    std::vector<Frame> stack{{&types_.at(root_), 0}};
    state[stack.back().def] = 1;
    while (!stack.empty()) {
        Frame &top = stack.back();
        if (top.next_field == top.def->fields.size()) {
            state[top.def] = 2;
            stack.pop_back();
            continue;
        }
        const FieldDef &f = top.def->fields[top.next_field++];
        if (f.prim != Prim::message)
            continue;
        const MessageDef *sub = &types_.at(f.type);
        int &st = state[sub];
        if (st == 2)
            continue;
        if (st == 1)
            fail(ErrorKind::bad_data, "definition of " + root_ + ": type " + sub->name + " contains itself (field " +
                                          top.def->name + "." + f.name + ")");
        if (stack.size() > static_cast<std::size_t>(kMaxDepth))
            fail(ErrorKind::bad_data, "definition of " + root_ + ": types nested deeper than " +
                                          std::to_string(kMaxDepth) + " levels (at " + sub->name + ")");
        st = 1;
        stack.push_back({sub, 0});
    }
}

const MessageDef *MessageSchema::find(const std::string &type) const
{
    const auto it = types_.find(normalize_type_name(type));
    return it == types_.end() ? nullptr : &it->second;
}

// The ROS 2 definitions (comments dropped; field lists as in common_interfaces
// sensor_msgs/msg/Imu.msg, geometry_msgs/msg/{Vector3,Quaternion,Vector3Stamped}.msg,
// std_msgs/msg/Header.msg and builtin_interfaces/msg/Time.msg).
std::string builtin_definition(const std::string &type)
{
    static const char *const kSep = "================================================================================\n";
    const std::string header = std::string(kSep) + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + kSep +
                               "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
    const std::string vector3 = std::string(kSep) + "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
    const std::string t = normalize_type_name(type);
    if (t == "sensor_msgs/Imu")
        return "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
               "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
               "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n" +
               header + kSep + "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n" + vector3;
    if (t == "geometry_msgs/Vector3Stamped")
        return "std_msgs/Header header\ngeometry_msgs/Vector3 vector\n" + header + vector3;
    return "";
}

} // namespace gyrf::core::bag
