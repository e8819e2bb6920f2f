// The frame of the HTML reports (imu_report.cpp, lot_report.cpp): one
// self-contained UTF-8 file, its style and script inline, a Content Security
// Policy that allows no fetch of anything (so it opens offline from a file
// and sends nothing anywhere), readable printed to PDF. Numbers are shown
// short and carry their exact value and the JSON field they come from
// (data-value, data-json), so a reader or a test can compare them.
#pragma once

#include <string>

namespace gyrf::core::report {

// Up to and including <body>: the doctype, the policy, the style, <h1>title.
std::string page_head(const std::string &title);

// The script (sorting tables by a header click, opening a unit's section
// from a link, copying a parameter file) and </body></html>.
std::string page_tail();

// A number as shown in a report: 4 significant digits ("2.198e-4", "0.5",
// "1234"), "-" for NaN or infinity.
std::string shown(double v, int digits = 4);

// A table cell of v: <td class="num" data-json="json_path" data-value="exact">
// prefix + shown(v)</td>; json_path "" leaves data-json out.
std::string number_cell(double v, const std::string &json_path, const std::string &prefix = "", int digits = 4);

} // namespace gyrf::core::report
