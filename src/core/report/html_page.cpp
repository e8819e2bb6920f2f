#include "report/html_page.hpp"

#include "report/markup.hpp"
#include "util/number_text.hpp"

#include <cmath>

namespace gyrf::core::report {

namespace {

// Nothing may be fetched: no scripts, styles, fonts or images from outside;
// the inline style and script allowed; images only as data: URLs.
const char *const kPolicy = "default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; "
                            "img-src data:; base-uri 'none'; form-action 'none'";

const char *const kStyle = R"css(
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1100px; color: #111; line-height: 1.35; padding: 0 1em; }
h1 { font-size: 1.45em; margin-bottom: 0.2em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.05em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #d0d0d0; padding: 0.2em 0.45em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; } td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.sortable th { cursor: pointer; user-select: none; } table.sortable th::after { content: " \2195"; color: #999; }
table.sortable th[aria-sort=ascending]::after { content: " \2191"; color: #000; }
table.sortable th[aria-sort=descending]::after { content: " \2193"; color: #000; }
.verdict-fail { color: #b00000; font-weight: bold; } .verdict-marginal { color: #a05a00; font-weight: bold; }
.verdict-pass { color: #106010; } .verdict-error { color: #b00000; } .outlier { background: #fff0f0; }
.warning { color: #8a4b00; } .meta td:first-child { font-weight: bold; }
pre { background: #f7f7f7; border: 1px solid #ddd; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
details.unit { border: 1px solid #ddd; margin: 0.4em 0; padding: 0.3em 0.6em; }
details.unit > summary { cursor: pointer; font-weight: bold; }
svg { max-width: 100%; height: auto; } button.copy { float: right; }
footer { margin-top: 2em; font-size: 0.8em; color: #666; }
@media print {
  button { display: none; } details.unit:not([open]), details.param-file:not([open]) { display: none; }
  body { max-width: none; margin: 0; } h2 { break-after: avoid; } svg, table { break-inside: avoid; }
}
)css";

const char *const kScript = R"js(
(function () {
  function key(cell) {
    var v = cell.getAttribute('data-sort');
    if (v === null) v = cell.getAttribute('data-value');
    if (v !== null && v !== '' && v !== 'null' && !isNaN(Number(v))) return { n: Number(v) };
    return { s: (v !== null && v !== 'null') ? v : cell.textContent.trim() };
  }
  function compare(a, b) {
    if (a.n !== undefined && b.n !== undefined) return a.n - b.n;
    if (a.n !== undefined) return -1;
    if (b.n !== undefined) return 1;
    return a.s < b.s ? -1 : a.s > b.s ? 1 : 0;
  }
  document.querySelectorAll('table.sortable').forEach(function (table) {
    table.querySelectorAll('thead th').forEach(function (th, col) {
      th.addEventListener('click', function () {
        var up = th.getAttribute('aria-sort') !== 'ascending';
        table.querySelectorAll('thead th').forEach(function (o) { o.removeAttribute('aria-sort'); });
        th.setAttribute('aria-sort', up ? 'ascending' : 'descending');
        var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) { var c = compare(key(a.cells[col]), key(b.cells[col])); return up ? c : -c; });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
  function openUnit(id) {
    var d = document.getElementById(id);
    if (!d) return;
    d.open = true;
    d.scrollIntoView();
  }
  document.querySelectorAll('a.open-unit').forEach(function (a) {
    a.addEventListener('click', function (e) { e.preventDefault(); openUnit(a.getAttribute('href').slice(1)); });
  });
  if (location.hash) openUnit(location.hash.slice(1));
  document.querySelectorAll('button.copy').forEach(function (b) {
    b.addEventListener('click', function () {
      var pre = document.getElementById(b.getAttribute('data-target'));
      var range = document.createRange();
      range.selectNodeContents(pre);
      var sel = window.getSelection();
      sel.removeAllRanges();
      sel.addRange(range);
      var done = function () { b.textContent = 'copied'; };
      if (navigator.clipboard && navigator.clipboard.writeText)
        navigator.clipboard.writeText(pre.textContent).then(done, function () { document.execCommand('copy'); done(); });
      else { document.execCommand('copy'); done(); }
    });
  });
})();
)js";

} // namespace

std::string page_head(const std::string &title)
{
    return std::string("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                       "<meta http-equiv=\"Content-Security-Policy\" content=\"") +
           kPolicy + "\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
           escape(title) + "</title>\n<style>" + kStyle + "</style></head>\n<body>\n<h1>" + escape(title) + "</h1>\n";
}

std::string page_tail() { return std::string("<script>") + kScript + "</script>\n</body></html>\n"; }

std::string shown(double v, int digits)
{
    if (!std::isfinite(v))
        return "-";
    const double a = std::abs(v);
    if (a != 0.0 && (a < 1e-3 || a >= 1e5)) {
        std::string t = scientific(v, digits - 1); // 2.198e-04
        const std::size_t e = t.find('e');
        std::string mant = t.substr(0, e), exp = t.substr(e + 1);
        const bool negative = exp[0] == '-';
        exp.erase(0, 1);
        while (exp.size() > 1 && exp[0] == '0')
            exp.erase(0, 1);
        return mant + "e" + (negative ? "-" : "") + exp;
    }
    return general(v, digits);
}

std::string number_cell(double v, const std::string &json_path, const std::string &prefix, int digits)
{
    std::string o = "<td class=\"num\"";
    if (!json_path.empty())
        o += " data-json=\"" + escape(json_path) + "\"";
    o += " data-value=\"" + (std::isfinite(v) ? shortest(v) : std::string("null")) + "\">" + escape(prefix) +
         shown(v, digits) + "</td>";
    return o;
}

} // namespace gyrf::core::report
