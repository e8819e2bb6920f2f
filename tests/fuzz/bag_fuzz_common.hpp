// Shared by the bag fuzz targets: every topic of a parsed container read to
// its end through the IMU reader (each topic whose type holds a reading), so
// the walk, the chunk decompression and the message decoding all see the
// input. Invariants: no crash, no read outside the input (ASan), and every
// failure an Error, never another exception.
#pragma once

#include "bag/imu_reader.hpp"
#include "util/error.hpp"

#include <cstdlib>

inline void drain(gyrf::core::bag::Container &bag)
{
    namespace bag_ns = gyrf::core::bag;
    for (const bag_ns::TopicInfo &t : bag.topics()) {
        try {
            bag_ns::ImuReader r(bag, t.name, "");
            std::int64_t ts[64];
            double g[192], a[192];
            std::uint64_t n = 0;
            while (std::size_t k = r.read(ts, g, a, 64))
                n += k;
            if (n != r.counters().messages)
                std::abort();
        } catch (const gyrf::core::Error &) {
        }
    }
}
