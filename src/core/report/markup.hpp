// Text into HTML and SVG: the escapes both need, so a unit or file name
// with <, & or quotes shows as written and never as markup.
#pragma once

#include <string>

namespace gyrf::core::report {

// &, <, >, " and ' as character references; other bytes unchanged (the page
// is UTF-8; bytes that are not valid UTF-8 are replaced by U+FFFD so the page
// stays well-formed).
std::string escape(const std::string &text);

} // namespace gyrf::core::report
