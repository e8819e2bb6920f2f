// Large work buffers backed by transparent huge pages where the kernel offers
// them (Linux, THP in "madvise" mode). Why: first-touch page faults dominate a
// fresh analysis here: 80 MB of 4 KiB pages took 19 500 faults and 0.22 s on
// this machine, half the time of a 1e7-sample Allan run; 2 MiB pages cut that
// to a few dozen faults.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gyrf::core {

// Makes v's capacity at least n doubles, advising huge pages for the new
// block before anything touches it. Contents are not kept when it grows.
template <class Alloc>
void reserve_huge(std::vector<double, Alloc> &v, std::size_t n)
{
    if (v.capacity() >= n)
        return;
    std::vector<double, Alloc>().swap(v);
    v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    const std::size_t bytes = n * sizeof(double);
    if (bytes >= 4 * kHuge) {
        // The 2 MiB-aligned interior of the block; advice failing is harmless.
        const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
        const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
        const std::uintptr_t last = (begin + bytes) & ~(kHuge - 1);
        if (last > first)
            madvise(reinterpret_cast<void *>(first), last - first, MADV_HUGEPAGE);
    }
#endif
}

} // namespace gyrf::core
