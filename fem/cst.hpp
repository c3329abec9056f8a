#pragma once
// Constant-strain triangle (CST) membrane element, plane stress, in its own plane.
#include <Eigen/Core>
#include <array>

#include "fem/triangle_frame.hpp"

namespace flexmem::fem {

// Strain-displacement matrix B (3 x 6): [eps_xx, eps_yy, gamma_xy] from in-plane
// displacements (u0, v0, u1, v1, u2, v2) in the element frame.
Eigen::Matrix<double, 3, 6> cst_strain_matrix(const TriangleFrame& frame);

// In-plane stiffness t A B^T C B (6 x 6) in the element frame, N/m.
Eigen::Matrix<double, 6, 6> cst_stiffness(const TriangleFrame& frame, const Eigen::Matrix3d& elasticity,
                                          double thickness);

// Strain of the element from global nodal displacements (3 per node).
Eigen::Vector3d cst_strain(const TriangleFrame& frame, const std::array<Eigen::Vector3d, 3>& displacements);

}  // namespace flexmem::fem
