// Pieces every parameter file shares: the provenance header (what wrote it,
// from what record, which axis choice and inflation, the warnings) and the
// interval comment of a single-valued field.
#pragma once

#include "imu/imu_characterisation.hpp"

#include <string>

namespace gyrf::core::imu {

// "# Written by libgyrf ... from FILE (...)" and the lines after it, each
// starting with `comment` ("#" or "%").
std::string provenance(const ImuCharacterisation &c, char comment = '#');

// "68 % [lo, hi]" of c x scale (lo clipped at 0), "upper bound (...)" when
// not resolved, "" without a sigma.
std::string interval_comment(const Chosen &c, double scale);

// The record's rate as the files give it ("%.6g").
std::string rate_text(const ImuCharacterisation &c);

// The gyro axes, or Error (state) when there are none.
void require_gyro(const ImuCharacterisation &c);

} // namespace gyrf::core::imu
