// The median of a sample, for the robust statistics of a characterisation
// and of a lot.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace gyrf::core {

// The median of v (the mean of the middle two for an even count), NaN when empty.
inline double median(std::vector<double> v)
{
    if (v.empty())
        return NAN;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

} // namespace gyrf::core
