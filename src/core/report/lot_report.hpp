// The report page of a lot (gyrf_lot_report, gyrf-lot.h; gyrf batch
// --report): the counts, the lot plot per sensor (every unit's curve, the
// outliers named, the median, the limits), a sortable table of the rows
// (outliers first, then by verdict), the lot statistics, and each unit's own
// curves and terms a click away. Numbers name their field of gyrf batch's
// JSON table (data-json: "rows.12.noise_density", "lot.groups.3.median").
#pragma once

#include "lot/lot.hpp"

#include <string>
#include <vector>

namespace gyrf::core::report {

// rows and summary as judge() left them; curves of the units (any order;
// a unit without one shows its terms alone). title "" gives "Lot report:
// <n> units".
std::string lot_report_html(const std::vector<lot::Row> &rows, const lot::Summary &summary, const lot::Limits &limits,
                            const std::vector<lot::Curve> &curves, const lot::AxisMap &axis_map,
                            const std::string &title);

} // namespace gyrf::core::report
