// Autocorrelation of a long real series by FFT, and the transform sizes it
// uses. The transforms are Eigen's (unsupported/Eigen/FFT, kissfft: Expat-
// compatible; FFTW is faster but GPL, which a library linked into
// navigation stacks must not pull in). Eigen's transform is not cache-
// blocked: past about 2^20 points it runs at 25-30 ns a point here (4-7 ns
// in cache) and a first call of 1.2e7 points spends as long again making its
// twiddles and faulting in its buffers. A long transform is therefore split
// into rows and columns of about sqrt(P) points each (the four-step
// algorithm: two passes of short, in-cache transforms, a twiddle
// multiplication between them, and blocked transposes in place), the real
// series packed two values to a complex one (half the work and memory).
#pragma once

#include <cstddef>
#include <vector>

namespace gyrf::core {

// Smallest n >= want whose only prime factors are 2, 3 and 5 (and even):
// the sizes Eigen's transform takes in radix 2-5 passes.
std::size_t fft_size(std::size_t want);

// The size P (doubles) of the buffer autocorrelation_in_place needs for L
// values and lags lags: about L + lags (P = 2 Q^2 >= L + lags, Q a transform size).
std::size_t autocorrelation_size(std::size_t L, std::size_t lags);

// R[k] = sum_{t < L - k} u[t] u[t + k] for k < lags (linear: no wrap; 0
// where k >= L), where buffer[0 .. P) holds u[0 .. L) then zeros, P =
// autocorrelation_size(L, lags). The buffer is overwritten (the transform
// runs in it: no other memory of its size). The absolute error of each R[k]
// is about eps sqrt(log2 P) R[0]. Throws std::bad_alloc (small tables).
// Pure; any thread.
void autocorrelation_in_place(double *buffer, std::size_t P, std::size_t L, std::size_t lags, double *R);

} // namespace gyrf::core
