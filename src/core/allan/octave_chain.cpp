#include "allan/octave_chain.hpp"

#include "util/hot_loops.hpp"

namespace gyrf::core {

namespace {

template <std::size_t K>
inline __attribute__((always_inline)) void chain_sums_impl(const double *const *q, std::size_t n, double *s)
{
    static_assert(K >= 1 && K <= kMaxChain, "chains of 1 to 4 factors");
    const double *q0 = q[0], *q1 = q[1], *q2 = q[2];
    const double *q3 = q[K > 1 ? 3 : 2], *q4 = q[K > 2 ? 4 : 2], *q5 = q[K > 3 ? 5 : 2];
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
#pragma omp simd reduction(+ : s0, s1, s2, s3)
    for (std::size_t i = 0; i < n; ++i) {
        const double base = q0[i], v1 = q1[i], v2 = q2[i];
        const double d0 = v2 - 2.0 * v1 + base;
        s0 += d0 * d0;
        if constexpr (K > 1) {
            const double v3 = q3[i];
            const double d1 = v3 - 2.0 * v2 + base;
            s1 += d1 * d1;
            if constexpr (K > 2) {
                const double v4 = q4[i];
                const double d2 = v4 - 2.0 * v3 + base;
                s2 += d2 * d2;
                if constexpr (K > 3) {
                    const double d3 = q5[i] - 2.0 * v4 + base;
                    s3 += d3 * d3;
                }
            }
        }
    }
    s[0] += s0;
    if constexpr (K > 1)
        s[1] += s1;
    if constexpr (K > 2)
        s[2] += s2;
    if constexpr (K > 3)
        s[3] += s3;
}

// One function per K: target_clones (util/hot_loops.hpp) marks functions,
// not template instances.
GYRF_HOT_CLONES
void chain_sums_1(const double *const *q, std::size_t n, double *s)
{
    chain_sums_impl<1>(q, n, s);
}
GYRF_HOT_CLONES
void chain_sums_2(const double *const *q, std::size_t n, double *s)
{
    chain_sums_impl<2>(q, n, s);
}
GYRF_HOT_CLONES
void chain_sums_3(const double *const *q, std::size_t n, double *s)
{
    chain_sums_impl<3>(q, n, s);
}
GYRF_HOT_CLONES
void chain_sums_4(const double *const *q, std::size_t n, double *s)
{
    chain_sums_impl<4>(q, n, s);
}

} // namespace

void chain_sums(std::size_t K, const double *const *q, std::size_t n, double *s)
{
    switch (K) {
    case 1: chain_sums_1(q, n, s); break;
    case 2: chain_sums_2(q, n, s); break;
    case 3: chain_sums_3(q, n, s); break;
    default: chain_sums_4(q, n, s); break;
    }
}

} // namespace gyrf::core
