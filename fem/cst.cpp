#include "fem/cst.hpp"

namespace flexmem::fem {

Eigen::Matrix<double, 3, 6> cst_strain_matrix(const TriangleFrame& f) {
  Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d& pj = f.xy[(i + 1) % 3];
    const Eigen::Vector2d& pk = f.xy[(i + 2) % 3];
    const double b = (pj.y() - pk.y()) / (2.0 * f.area);  // d L_i / dx
    const double c = (pk.x() - pj.x()) / (2.0 * f.area);  // d L_i / dy
    B(0, 2 * i) = b;
    B(1, 2 * i + 1) = c;
    B(2, 2 * i) = c;
    B(2, 2 * i + 1) = b;
  }
  return B;
}

Eigen::Matrix<double, 6, 6> cst_stiffness(const TriangleFrame& f, const Eigen::Matrix3d& C, double t) {
  const Eigen::Matrix<double, 3, 6> B = cst_strain_matrix(f);
  return (t * f.area) * B.transpose() * C * B;
}

Eigen::Vector3d cst_strain(const TriangleFrame& f, const std::array<Eigen::Vector3d, 3>& u) {
  Eigen::Matrix<double, 6, 1> q;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d local = f.axes * u[i];
    q(2 * i) = local.x();
    q(2 * i + 1) = local.y();
  }
  return cst_strain_matrix(f) * q;
}

}  // namespace flexmem::fem
