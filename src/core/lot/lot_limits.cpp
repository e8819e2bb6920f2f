// The limits file of a lot (docs/fleet.md), read with yaml-cpp.
#include "lot/lot.hpp"

#include "util/error.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

namespace gyrf::core::lot {

namespace {

[[noreturn]] void refuse(const std::string &text)
{
    fail(ErrorKind::invalid_argument, text);
}

// A mapping's key as text; a key that is not a scalar ({a: 1}: 2, [x]: 3)
// is refused naming the file and its line.
std::string yaml_key(const YAML::Node &k, const std::string &file)
{
    if (!k.IsScalar())
        refuse(file + ":" + std::to_string(k.Mark().line + 1) + ": a key that is not a name");
    return k.Scalar();
}

double yaml_number(const YAML::Node &n, const std::string &file, const std::string &key)
{
    double v = NAN;
    try {
        v = n.as<double>();
    } catch (const YAML::Exception &) {
        refuse(file + ": " + key + ": not a number");
    }
    if (!std::isfinite(v) || v < 0.0)
        refuse(file + ": " + key + ": must be a finite number >= 0");
    return v;
}

TermLimit term_limit(const YAML::Node &node, const std::string &path, const std::string &where)
{
    TermLimit tl;
    if (node.IsScalar()) {
        tl.max = yaml_number(node, path, where);
    } else if (node.IsMap()) {
        for (const auto &b : node) {
            const std::string bound = yaml_key(b.first, path);
            if (bound == "max")
                tl.max = yaml_number(b.second, path, where + "." + bound);
            else if (bound == "min")
                tl.min = yaml_number(b.second, path, where + "." + bound);
            else
                refuse(path + ": " + where + "." + bound + ": unknown bound (min, max)");
        }
    } else {
        refuse(path + ": " + where + ": a number (the maximum) or {min:, max:}");
    }
    if (std::isfinite(tl.min) && std::isfinite(tl.max) && tl.min > tl.max)
        refuse(path + ": " + where + ": min > max");
    return tl;
}

} // namespace

namespace {
Limits limits_of(const YAML::Node &root, const std::string &path);
} // namespace

Limits read_limits(const std::string &path)
{
    if (path.empty())
        return {};
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile &) {
        fail(ErrorKind::io, path + ": cannot read the limits file");
    } catch (const YAML::Exception &e) {
        refuse(path + ":" + std::to_string(e.mark.line + 1) + ": not YAML: " + e.msg);
    }
    return limits_of(root, path);
}

Limits read_limits_text(const std::string &text, const std::string &name)
{
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception &e) {
        refuse(name + ":" + std::to_string(e.mark.line + 1) + ": not YAML: " + e.msg);
    }
    return limits_of(root, name);
}

namespace {
Limits limits_of(const YAML::Node &root, const std::string &path)
{
    Limits l;
    l.file = path;
    if (!root.IsMap())
        refuse(path + ": the limits file must be a mapping (gyroscope:, accelerometer:, min_hours:, k_sigma:)");
    for (const auto &entry : root) {
        const std::string key = yaml_key(entry.first, path);
        if (key == "min_hours") {
            l.min_hours = yaml_number(entry.second, path, key);
        } else if (key == "k_sigma") {
            l.k_sigma = yaml_number(entry.second, path, key);
            if (!(l.k_sigma > 0.0))
                refuse(path + ": k_sigma: must be > 0");
        } else if (key == "gyroscope" || key == "accelerometer") {
            if (!entry.second.IsMap())
                refuse(path + ": " + key + ": a mapping of noise_density, bias_instability, random_walk");
            for (const auto &t : entry.second) {
                const std::string term = yaml_key(t.first, path);
                if (std::find_if(std::begin(kTerms), std::end(kTerms), [&](const char *k) { return term == k; }) ==
                    std::end(kTerms))
                    refuse(path + ": " + key + "." + term + ": unknown term (noise_density, bias_instability, random_walk)");
                l.terms[key][term] = term_limit(t.second, path, key + "." + term);
            }
        } else {
            refuse(path + ": unknown key " + key + " (gyroscope, accelerometer, min_hours, k_sigma)");
        }
    }
    return l;
}
} // namespace

} // namespace gyrf::core::lot
