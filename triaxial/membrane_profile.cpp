#include "triaxial/membrane_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace flexmem::triaxial {

MembraneProfile membrane_profile(const std::vector<Eigen::Vector3d>& positions, double bottom_z, double top_z, int bins,
                                 double axis_x, double axis_y) {
  if (bins < 1) throw Error("membrane profile: bins = " + std::to_string(bins) + " must be >= 1");
  if (!(top_z > bottom_z)) throw Error("membrane profile: top_z must lie above bottom_z");
  MembraneProfile out;
  const double width = (top_z - bottom_z) / bins;
  std::vector<double> sum(bins, 0.0);
  out.nodes.assign(bins, 0);
  for (const auto& p : positions) {
    if (p.z() < bottom_z || p.z() > top_z) continue;
    const int k = std::min(bins - 1, static_cast<int>((p.z() - bottom_z) / width));
    sum[k] += std::hypot(p.x() - axis_x, p.y() - axis_y);
    ++out.nodes[k];
  }
  for (int k = 0; k < bins; ++k) {
    out.z.push_back(bottom_z + (k + 0.5) * width);
    out.radius.push_back(out.nodes[k] > 0 ? sum[k] / out.nodes[k] : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

double barrelling(const MembraneProfile& profile) {
  double largest = 0.0;
  for (double r : profile.radius)
    if (std::isfinite(r)) largest = std::max(largest, r);
  const double ends = 0.5 * (profile.radius.front() + profile.radius.back());
  return std::isfinite(ends) && ends > 0.0 ? largest / ends - 1.0 : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace flexmem::triaxial
