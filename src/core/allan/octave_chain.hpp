// Sums of squared second differences of a chain of averaging factors m_0,
// m_1 = 2 m_0, ..., m_{K-1} (the octave taus) side by side: the term of m_k
// reads the angle at offsets 0, m_k and 2 m_k = m_{k+1}, so K factors read
// K + 2 streams instead of 3 K. The Allan sums are bound by those loads
// (from the cache) or by that traffic (from memory): the batch statistics
// and the stream both sum through here.
#pragma once

#include <cstddef>

namespace gyrf::core {

constexpr std::size_t kMaxChain = 4;

// For K = 1 .. kMaxChain and the K + 2 streams q[0] .. q[K+1] (each read at
// q[j][0 .. n)), adds to s[k] (k < K) the sum over i < n of
// ((q[k+2][i] - 2 q[k+1][i]) + q[0][i])^2. The batch passes q[0] = x + i0,
// q[j] = x + i0 + m_{j-1}, q[K+1] = x + i0 + 2 m_{K-1}; the stream the angles
// i, i - m_0, ..., i - 2 m_{K-1} of its ring (the same terms). Each sum is one
// vectorised reduction of the same shape for every K, so a factor's sum
// rounds the same in a chain as alone. Pure; any thread.
void chain_sums(std::size_t K, const double *const *q, std::size_t n, double *s);

} // namespace gyrf::core
