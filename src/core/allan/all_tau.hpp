// The overlapping Allan sums at every averaging factor 1 .. M at once, in
// O(N log N) instead of O(N) per factor: from the autocorrelation of the
// angle's increments (one FFT) and the cross sums of the record's two ends
// (a divide and conquer of FFTs). Written here: the method is the product's
// own; the transforms are Eigen's (unsupported/Eigen/FFT, already a
// dependency; FFTW is faster but GPL, which an Expat library linked into
// navigation stacks must not pull in).
//
// The sum at factor m, S(m) = sum_{i < N-2m} (x_{i+2m} - 2 x_{i+m} + x_i)^2,
// is a weighted sum of the increments' autocorrelation (the full linear
// correlation of the increments with the step kernel) less the squares of
// the partial terms at the two ends; the increments are first detrended
// (their mean and slope removed: a rate offset or ramp would make the
// products large and the cancellation cost every digit) and the ramp's share
// put back in closed form. Where the cancellation still leaves too few
// digits (short factors of a record dominated by a random walk of the rate)
// the estimate of the relative error says so, and the caller sums directly.
#pragma once

#include "allan/statistics.hpp"

#include <cstddef>
#include <vector>

namespace gyrf::core {

// Estimated relative error above which a factor's FFT sum is not used
// (the caller sums it directly). The comparison with the direct sums
// (tests/unit/test_all_tau.cpp) asks 1e-9; the estimate overstates the
// error measured on the test's records (a real gyro, a real OCXO, a rate
// random walk, a bias with a ramp, an angle on a steep line, white noise) by
// 12x or more, so this leaves three orders of margin.
constexpr double kAllTauTolerance = 1e-11;

struct AllTauSums {
    // sum[m] for m = 1 .. M (sum[0] unused): S(m) as above.
    std::vector<double> sum;
    // rel_error[m]: the estimated relative error of sum[m] (+inf where the
    // sum is not positive); above kAllTauTolerance the sum must not be used.
    std::vector<double> rel_error;
};

// S(m) for m = 1 .. M of the angle series x[0 .. N), 2 M <= N - 1, and the
// side work (statistics.hpp: each run(k) once, in any thread) once a thread
// is free of the sums. Allocates about 8 (N + 2 M) + 200 M bytes of working
// memory (the transform of about N + 2 M points, the ends' sums; on huge
// pages); on up to two
// threads (the autocorrelation and the ends' sums side by side, then the side
// work), with results that do not depend on them. Throws std::bad_alloc, and
// what the side work throws. Pure otherwise; any thread.
AllTauSums oadev_sums_all(const AngleSeries &x, std::size_t M, const SideWork &side = {});

} // namespace gyrf::core
