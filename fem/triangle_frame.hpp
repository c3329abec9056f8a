#pragma once
// Local Cartesian frame of a flat 3-node triangle in 3D: e1 along edge 0->1, e3 the
// right-hand normal, e2 = e3 x e1; node coordinates in that plane.
#include <Eigen/Core>
#include <array>

namespace flexmem::fem {

struct TriangleFrame {
  Eigen::Matrix3d axes;                // rows e1, e2, e3 (global -> local rotation)
  std::array<Eigen::Vector2d, 3> xy;  // node coordinates in the element plane, node 0 at origin
  double area = 0.0;                  // m^2
};

// Throws flexmem::Error for a degenerate (zero-area) triangle.
TriangleFrame make_triangle_frame(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2);

}  // namespace flexmem::fem
