#include "coupling/triangle_bins.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace flexmem::coupling {

TriangleBins::TriangleBins(std::span<const Eigen::Vector3d> nodes, std::span<const std::array<int, 3>> triangles,
                           double cell, double margin)
    : cell_(cell), margin_(margin) {
  if (!(cell > 0.0) || !std::isfinite(cell)) throw Error("triangle bins: cell size must be > 0");
  if (!(margin >= 0.0) || !std::isfinite(margin)) throw Error("triangle bins: margin must be >= 0");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : nodes) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  origin_ = lo - Eigen::Vector3d::Constant(margin + cell);
  const Eigen::Vector3d span = hi - lo + Eigen::Vector3d::Constant(2.0 * (margin + cell));
  for (int d = 0; d < 3; ++d) dims_[d] = std::max(1, static_cast<int>(std::ceil(span[d] / cell)));

  // Two passes (count, fill) over the cells each inflated box covers.
  auto cover = [&](const std::array<int, 3>& t, auto&& visit) {
    Eigen::Vector3d a = nodes[t[0]], b = nodes[t[0]];
    for (int v : t) {
      a = a.cwiseMin(nodes[v]);
      b = b.cwiseMax(nodes[v]);
    }
    const Eigen::Vector3i c0 = cell_of(a - Eigen::Vector3d::Constant(margin));
    const Eigen::Vector3i c1 = cell_of(b + Eigen::Vector3d::Constant(margin));
    for (int z = c0.z(); z <= c1.z(); ++z)
      for (int y = c0.y(); y <= c1.y(); ++y)
        for (int x = c0.x(); x <= c1.x(); ++x) visit(key({x, y, z}));
  };
  start_.assign(static_cast<std::size_t>(dims_.prod()) + 1, 0);
  for (const auto& t : triangles) cover(t, [&](long k) { ++start_[k + 1]; });
  for (std::size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
  entries_.resize(start_.back());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < static_cast<int>(triangles.size()); ++i) cover(triangles[i], [&](long k) { entries_[fill[k]++] = i; });
}

Eigen::Vector3i TriangleBins::cell_of(const Eigen::Vector3d& p) const {
  Eigen::Vector3i c;
  for (int d = 0; d < 3; ++d) {
    c[d] = std::clamp(static_cast<int>(std::floor((p[d] - origin_[d]) / cell_)), 0, dims_[d] - 1);
  }
  return c;
}

long TriangleBins::key(const Eigen::Vector3i& c) const {
  return (static_cast<long>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
}

void TriangleBins::candidates(const Eigen::Vector3d& point, std::vector<int>& out) const {
  out.clear();
  const long k = key(cell_of(point));
  out.assign(entries_.begin() + start_[k], entries_.begin() + start_[k + 1]);
}

}  // namespace flexmem::coupling
