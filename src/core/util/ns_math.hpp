// Differences of int64 nanosecond stamps without signed overflow: a bag's
// stamps come from the file, and two valid stamps (a header second of -4e9
// and one of +4e9) can lie more than 2^63 ns apart.
#pragma once

#include <cstdint>

namespace gyrf::core {

// a - b in ns, as a double (exact up to 2^53 ns, about 104 days).
inline double ns_difference(std::int64_t a, std::int64_t b)
{
    // The difference of two int64s always fits a uint64 in magnitude.
    if (a >= b)
        return static_cast<double>(static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b));
    return -static_cast<double>(static_cast<std::uint64_t>(b) - static_cast<std::uint64_t>(a));
}

} // namespace gyrf::core
