#include "dem/step_timing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flexmem::dem {

std::string describe_step_timing(const StepTiming& t, double step_seconds) {
  if (t.steps <= 0 || !(step_seconds > 0.0)) return {};
  std::vector<std::pair<std::string, double>> parts = {
      {"first kick and drift", t.kick_drift}, {"neighbour lists", t.neighbour_lists}, {"pairs", t.pairs},
      {"membrane lattice pairs", t.lattice_pairs}, {"walls and loads", t.walls_and_loads}, {"bonds", t.bonds},
      {"implicit dashpots", t.implicit_dashpots},
      {"second kick", t.second_kick}};
  for (const auto& [name, seconds] : t.contributors) parts.emplace_back(name, seconds);
  double timed = 0.0;
  for (const auto& part : parts) timed += part.second;
  std::stable_sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  parts.emplace_back("other", std::max(0.0, step_seconds - timed));
  std::string out;
  for (const auto& [name, seconds] : parts) {
    const double percent = 100.0 * seconds / step_seconds;
    if (std::lround(percent) < 1) continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s %.0f %%", out.empty() ? "" : ", ", name.c_str(), percent);
    out += buf;
  }
  return out;
}

}  // namespace flexmem::dem
