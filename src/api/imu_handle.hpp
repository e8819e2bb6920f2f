// The gyrf_imu handle (gyrf-imu.h), shared by the shims that read it
// (api/imu.cpp, and api/lot.cpp's gyrf_lot_add_imu).
#pragma once

#include "api/guard.hpp"
#include "imu/imu_characterisation.hpp"

#include <cstdint>

namespace gyrf::api {
constexpr std::uint32_t kTagImu = 0x6779696du; // "gyim"
} // namespace gyrf::api

struct gyrf_imu : gyrf::api::HandleBase {
    gyrf_imu() : HandleBase(gyrf::api::kTagImu) {}
    gyrf::core::imu::ImuCharacterisation c;
    bool record_set = false;
};
