// The choices of an enumerated library family (estimation methods,
// resamplers, Allan statistics, noise terms), read from the C API's name
// functions: a value the library adds appears in every subcommand's options
// and help without an edit here.
#pragma once

#include <gyrf/gyrf.h>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace gyrf_tool {

// The names of values 0, 1, 2, ... up to the first without one.
template <class E>
std::vector<std::string> family_names(const char *(*name_of)(E))
{
    std::vector<std::string> names;
    for (int i = 0;; ++i) {
        const char *n = name_of(static_cast<E>(i));
        if (n == nullptr)
            return names;
        names.emplace_back(n);
    }
}

// Every method's name, comma-separated ("kf,ukf,...").
inline std::string all_methods()
{
    std::string out;
    for (const std::string &n : family_names(gyrf_method_name))
        out += (out.empty() ? "" : ",") + n;
    return out;
}

// "a, b (default) or c".
inline std::string choice_list(const std::vector<std::string> &names, const std::string &default_name)
{
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0)
            out += i + 1 == names.size() ? " or " : ", ";
        out += names[i];
        if (names[i] == default_name)
            out += " (default)";
    }
    return out;
}

// An option whose value is one of the family's names; `var` holds the
// default. Help: "<lead>a, b (default) or c".
template <class E>
CLI::Option *add_choice_option(CLI::App *cmd, const std::string &flag, std::string &var, const char *(*name_of)(E),
                               const std::string &lead = "")
{
    const std::vector<std::string> names = family_names(name_of);
    return cmd->add_option(flag, var, lead + choice_list(names, var))->check(CLI::IsMember(names));
}

// The value of a name the option already checked.
template <class E>
E family_value(gyrf_status (*from_name)(const char *, E *), const std::string &name)
{
    E v{};
    if (from_name(name.c_str(), &v) != GYRF_OK)
        throw std::invalid_argument("unknown name " + name); // unreachable behind add_choice_option
    return v;
}

// A particle method (random; particles, seed and resampler apply).
inline bool is_particle(gyrf_method m)
{
    return gyrf_method_is_particle(m) == 1;
}

// Every method that is (or is not) a particle method, in enum order.
inline std::vector<gyrf_method> particle_methods(bool particle)
{
    std::vector<gyrf_method> out;
    for (int i = 0; gyrf_method_name(static_cast<gyrf_method>(i)) != nullptr; ++i)
        if (is_particle(static_cast<gyrf_method>(i)) == particle)
            out.push_back(static_cast<gyrf_method>(i));
    return out;
}

} // namespace gyrf_tool
