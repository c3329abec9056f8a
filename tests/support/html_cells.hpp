#pragma once
// Reading numbers back from the report's HTML tables (tests of report/ and of `flexmem report`).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace flexmem::testing {

// The cells of the first table row at or after `from` in `page` whose first cell is `first`;
// empty if there is none.
inline std::vector<std::string> html_row_cells(const std::string& page, std::size_t from, const std::string& first) {
  std::vector<std::string> cells;
  const auto start = page.find("<tr><td>" + first + "</td>", from);
  if (start == std::string::npos) return cells;
  const auto end = page.find("</tr>", start);
  for (auto p = page.find("<td>", start); p < end; p = page.find("<td>", p + 1))
    cells.push_back(page.substr(p + 4, page.find("</td>", p) - p - 4));
  return cells;
}

// The last "<th>eps_a = X %</th>" of the table header after `from`: X as printed ("3.0").
inline std::string html_last_strain_header(const std::string& page, std::size_t from) {
  const std::string tag = "<th>eps_a = ";
  const auto last = page.rfind(tag, page.find("</tr>", from));
  if (last == std::string::npos || last < from) return "";
  return page.substr(last + tag.size(), page.find(" %", last) - last - tag.size());
}

// "12.34 ± 0.56" -> {12.34, 0.56}; "12.34" -> {12.34, NaN}.
inline std::pair<double, double> mean_plus_minus(const std::string& cell) {
  const std::string pm = "±";
  const auto at = cell.find(pm);
  if (at == std::string::npos) return {std::stod(cell), NAN};
  return {std::stod(cell.substr(0, at)), std::stod(cell.substr(at + pm.size()))};
}

}  // namespace flexmem::testing
