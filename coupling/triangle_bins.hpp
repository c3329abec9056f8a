#pragma once
// Uniform cell grid of membrane triangles, each binned by its bounding box inflated by a
// margin, so one lookup returns every triangle a sphere of radius <= margin could touch.
// Rebuilt when nodes have moved more than the skin (as the DEM neighbour list).
#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

namespace flexmem::coupling {

class TriangleBins {
 public:
  // cell: edge length of a grid cell (m); margin: reach added around each triangle (m).
  TriangleBins(std::span<const Eigen::Vector3d> nodes, std::span<const std::array<int, 3>> triangles, double cell,
               double margin);

  // Triangles whose inflated box contains `point` (sorted, unique).
  void candidates(const Eigen::Vector3d& point, std::vector<int>& out) const;

  double margin() const { return margin_; }

 private:
  long key(const Eigen::Vector3i& c) const;
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const;

  Eigen::Vector3d origin_;
  Eigen::Vector3i dims_;
  double cell_ = 0.0, margin_ = 0.0;
  std::vector<int> start_;    // CSR over cells
  std::vector<int> entries_;  // triangle ids
};

}  // namespace flexmem::coupling
