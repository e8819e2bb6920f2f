// Autocorrelation of a long real series by FFT, and the transform sizes it
// uses. The transforms are Eigen's (unsupported/Eigen/FFT, kissfft: Expat-
// compatible; FFTW is faster but GPL, which a library linked into
// navigation stacks must not pull in). Eigen's transform is not cache-
// blocked: past about 2^20 points it runs at 25-30 ns a point here (4-7 ns
// in cache) and a first call of 1.2e7 points spends as long again making its
// twiddles and faulting in its buffers. A long transform is therefore split
// into rows and columns of about sqrt(P) points each (the four-step
// algorithm: two passes of short, in-cache transforms, a twiddle
// multiplication between them, and blocked transposes), on buffers backed
// by huge pages.
#pragma once

#include <cstddef>
#include <vector>

namespace gyrf::core {

// Smallest n >= want whose only prime factors are 2, 3 and 5 (and even):
// the sizes Eigen's transform takes in radix 2-5 passes.
std::size_t fft_size(std::size_t want);

// R[k] = sum_{t < L - k} u[t] u[t + k] for k < lags (linear: no wrap; 0
// where k >= L) of u[0 .. L). The absolute error of each R[k] is about
// eps sqrt(log2 P) R[0] (P about L + lags the transform's size). Allocates
// about 32 (L + lags) bytes of working memory; throws std::bad_alloc. Pure;
// any thread.
std::vector<double> autocorrelation(const double *u, std::size_t L, std::size_t lags);

} // namespace gyrf::core
