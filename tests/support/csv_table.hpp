#pragma once
// A CSV file as rows of column -> text, and a run's history.csv read back independently of the
// code under test (for the ensemble checks of compare --seeds and the report).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace flexmem::testing {

using CsvTable = std::vector<std::map<std::string, std::string>>;

inline CsvTable read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> header;
  CsvTable rows;
  auto cells = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream s(l);
    for (std::string c; std::getline(s, c, ',');) out.push_back(c);
    return out;
  };
  if (std::getline(in, line)) header = cells(line);
  while (std::getline(in, line)) {
    const auto c = cells(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < c.size(); ++k) row[header[k]] = c[k];
    rows.push_back(row);
  }
  return rows;
}

// `column` of a run's history.csv at axial strain e, interpolated linearly between shear rows.
inline double history_value_at(const std::filesystem::path& run, const std::string& column, double e) {
  double e0 = NAN, v0 = NAN;
  for (auto& row : read_csv(run / "history.csv")) {
    if (row["stage"] != "shear" && row["stage"] != "done") continue;
    const double ea = std::stod(row["axial_strain"]), v = std::stod(row[column]);
    if (ea >= e) return std::isnan(e0) || ea == e0 ? v : v0 + (v - v0) * (e - e0) / (ea - e0);
    e0 = ea;
    v0 = v;
  }
  return v0;
}

// The largest value of `column` over a run's shear rows in its history.csv.
inline double history_max(const std::filesystem::path& run, const std::string& column) {
  double peak = -INFINITY;
  for (auto& row : read_csv(run / "history.csv"))
    if (row["stage"] == "shear" || row["stage"] == "done") peak = std::max(peak, std::stod(row[column]));
  return peak;
}

}  // namespace flexmem::testing
