#include "fem/dkt.hpp"

namespace flexmem::fem {
namespace {

// Slopes (g_x, g_y) at the 6 quadratic nodes (corners 0-2, mid-edges 01, 12, 20) from the 9 dofs.
Eigen::Matrix<double, 12, 9> slope_interpolation(const std::array<Eigen::Vector2d, 3>& xy) {
  Eigen::Matrix<double, 12, 9> T = Eigen::Matrix<double, 12, 9>::Zero();
  // Corner i: g = grad w = (-theta_y, theta_x).
  auto corner = [](int i) {
    Eigen::Matrix<double, 2, 9> G = Eigen::Matrix<double, 2, 9>::Zero();
    G(0, 3 * i + 2) = -1.0;
    G(1, 3 * i + 1) = 1.0;
    return G;
  };
  for (int i = 0; i < 3; ++i) T.block<2, 9>(2 * i, 0) = corner(i);
  for (int e = 0; e < 3; ++e) {
    const int i = e, j = (e + 1) % 3;
    const Eigen::Vector2d d = xy[j] - xy[i];
    const double L = d.norm();
    const Eigen::Vector2d s = d / L, n(-s.y(), s.x());
    const Eigen::Matrix<double, 2, 9> Gi = corner(i), Gj = corner(j);
    // Cubic w along the edge: w,s(mid) = 3 (w_j - w_i) / (2 L) - (w,s_i + w,s_j) / 4.
    Eigen::Matrix<double, 1, 9> gs = -0.25 * s.transpose() * (Gi + Gj);
    gs(3 * j) += 1.5 / L;
    gs(3 * i) -= 1.5 / L;
    // Linear normal slope along the edge.
    const Eigen::Matrix<double, 1, 9> gn = 0.5 * n.transpose() * (Gi + Gj);
    T.block<2, 9>(6 + 2 * e, 0) = s * gs + n * gn;
  }
  return T;
}

}  // namespace

Eigen::Matrix<double, 3, 9> dkt_curvature_matrix(const std::array<Eigen::Vector2d, 3>& xy, const Eigen::Vector3d& l) {
  const double twice_area =
      (xy[1].x() - xy[0].x()) * (xy[2].y() - xy[0].y()) - (xy[2].x() - xy[0].x()) * (xy[1].y() - xy[0].y());
  Eigen::Vector3d dldx, dldy;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d& pj = xy[(i + 1) % 3];
    const Eigen::Vector2d& pk = xy[(i + 2) % 3];
    dldx(i) = (pj.y() - pk.y()) / twice_area;
    dldy(i) = (pk.x() - pj.x()) / twice_area;
  }
  // Quadratic shape-function derivatives: corners L_i (2 L_i - 1), mid-edges 4 L_i L_j.
  Eigen::Matrix<double, 6, 1> nx, ny;
  for (int i = 0; i < 3; ++i) {
    nx(i) = (4.0 * l(i) - 1.0) * dldx(i);
    ny(i) = (4.0 * l(i) - 1.0) * dldy(i);
    const int j = (i + 1) % 3;
    nx(3 + i) = 4.0 * (l(j) * dldx(i) + l(i) * dldx(j));
    ny(3 + i) = 4.0 * (l(j) * dldy(i) + l(i) * dldy(j));
  }
  Eigen::Matrix<double, 3, 12> Bg = Eigen::Matrix<double, 3, 12>::Zero();
  for (int a = 0; a < 6; ++a) {
    Bg(0, 2 * a) = nx(a);
    Bg(1, 2 * a + 1) = ny(a);
    Bg(2, 2 * a) = ny(a);
    Bg(2, 2 * a + 1) = nx(a);
  }
  return Bg * slope_interpolation(xy);
}

Eigen::Matrix<double, 9, 9> dkt_stiffness(const std::array<Eigen::Vector2d, 3>& xy, const Eigen::Matrix3d& D) {
  const double area =
      0.5 * ((xy[1].x() - xy[0].x()) * (xy[2].y() - xy[0].y()) - (xy[2].x() - xy[0].x()) * (xy[1].y() - xy[0].y()));
  Eigen::Matrix<double, 9, 9> K = Eigen::Matrix<double, 9, 9>::Zero();
  // Curvature is linear, so 3 interior points integrate the quadratic energy exactly.
  const Eigen::Vector3d points[3] = {{2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 6, 2.0 / 3}};
  for (const Eigen::Vector3d& l : points) {
    const Eigen::Matrix<double, 3, 9> B = dkt_curvature_matrix(xy, l);
    K += (area / 3.0) * B.transpose() * D * B;
  }
  return K;
}

}  // namespace flexmem::fem
