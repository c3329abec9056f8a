#pragma once
// Discrete Kirchhoff triangle (DKT, Batoz, Bathe & Ho 1980) plate-bending element in its
// own plane. Nodal dofs (w, theta_x, theta_y) per node, theta the rotation vector
// components about the element axes, so w,x = -theta_y and w,y = theta_x at the corners.
//
// Built from its definition rather than from tabulated coefficients: a quadratic slope
// field g ~ grad w on the 6-node triangle, with g = grad w at the corners, the tangential
// slope at mid-edges from a cubic w along the edge and the normal slope linear along it.
#include <Eigen/Core>
#include <array>

namespace flexmem::fem {

// Curvature-dofs matrix (3 x 9) at area coordinates (l0, l1, l2):
// [g_x,x, g_y,y, g_x,y + g_y,x] = B q.
Eigen::Matrix<double, 3, 9> dkt_curvature_matrix(const std::array<Eigen::Vector2d, 3>& xy, const Eigen::Vector3d& l);

// Bending stiffness (9 x 9), integrated exactly with 3 Gauss points; D in N m.
Eigen::Matrix<double, 9, 9> dkt_stiffness(const std::array<Eigen::Vector2d, 3>& xy, const Eigen::Matrix3d& rigidity);

}  // namespace flexmem::fem
