// Vectors whose growth leaves new elements default-initialised (for double:
// not written at all) instead of value-initialised (zeroed). Why: a work
// array that is written in full before it is read, such as the Allan
// analysis's angle series, otherwise costs a zero-filling pass of its own
// (80 MB for 1e7 samples, in the one thread that resizes it, which also
// takes every first-touch page fault); left unwritten, the pages are faulted
// in by the threads that fill them.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace gyrf::core {

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() noexcept = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U> &) noexcept
    {
    }
    // Default-initialisation where std::allocator would value-initialise.
    template <class U>
    void construct(U *p) noexcept(std::is_nothrow_default_constructible_v<U>)
    {
        ::new (static_cast<void *>(p)) U;
    }
    template <class U, class... Args>
    void construct(U *p, Args &&...args)
    {
        ::new (static_cast<void *>(p)) U(std::forward<Args>(args)...);
    }
};

// A vector of doubles whose resize does not zero the new elements.
using UninitDoubles = std::vector<double, DefaultInitAllocator<double>>;

} // namespace gyrf::core
