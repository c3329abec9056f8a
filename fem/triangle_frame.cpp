#include "fem/triangle_frame.hpp"

#include <Eigen/Geometry>

#include "core/error.hpp"

namespace flexmem::fem {

TriangleFrame make_triangle_frame(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2) {
  const Eigen::Vector3d a = x1 - x0, b = x2 - x0;
  const Eigen::Vector3d normal = a.cross(b);
  const double twice_area = normal.norm();
  if (!(twice_area > 1e-14 * a.squaredNorm())) throw Error("degenerate triangle (zero area) in the membrane mesh");
  TriangleFrame f;
  const Eigen::Vector3d e1 = a.normalized(), e3 = normal / twice_area, e2 = e3.cross(e1);
  f.axes.row(0) = e1.transpose();
  f.axes.row(1) = e2.transpose();
  f.axes.row(2) = e3.transpose();
  f.xy[0] = Eigen::Vector2d::Zero();
  f.xy[1] = Eigen::Vector2d(a.norm(), 0.0);
  f.xy[2] = Eigen::Vector2d(e1.dot(b), e2.dot(b));
  f.area = 0.5 * twice_area;
  return f;
}

}  // namespace flexmem::fem
