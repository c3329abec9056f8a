#include "fem/membrane_svk.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "fem/triangle_frame.hpp"

namespace flexmem::fem {
namespace {

using Matrix32 = Eigen::Matrix<double, 3, 2>;

// Nodal internal forces from H = -A0 t P Dm^-T: columns are nodes 1 and 2, node 0 balances.
std::array<Eigen::Vector3d, 3> nodal_forces(const Matrix32& H) {
  return {-(H.col(0) + H.col(1)), H.col(0), H.col(1)};
}

}  // namespace

Matrix32 deformation_gradient(const SvkTriangle& e, const std::array<Eigen::Vector3d, 3>& x) {
  Matrix32 ds;
  ds.col(0) = x[1] - x[0];
  ds.col(1) = x[2] - x[0];
  return ds * e.inverse_reference_edges;
}

Eigen::Matrix2d plane_stress(const Eigen::Matrix3d& C, const Eigen::Matrix2d& E) {
  const Eigen::Vector3d s = C * Eigen::Vector3d(E(0, 0), E(1, 1), 2.0 * E(0, 1));
  Eigen::Matrix2d S;
  S << s[0], s[2], s[2], s[1];
  return S;
}

std::array<Eigen::Vector3d, 3> element_nodal_forces(const SvkTriangle& e, double t, const Matrix32& F,
                                                    const Eigen::Matrix2d& S) {
  const double volume = e.reference_area * t;
  return nodal_forces(-volume * (F * S) * e.inverse_reference_edges.transpose());
}

SvkTriangle make_svk_triangle(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1, const Eigen::Vector3d& X2) {
  const TriangleFrame frame = make_triangle_frame(X0, X1, X2);
  Eigen::Matrix2d Dm;
  Dm.col(0) = frame.xy[1];
  Dm.col(1) = frame.xy[2];
  return {Dm.inverse(), frame.area};
}

SvkResponse svk_response(const SvkTriangle& e, const Eigen::Matrix3d& C, double t,
                         const std::array<Eigen::Vector3d, 3>& x) {
  const Matrix32 F = deformation_gradient(e, x);
  SvkResponse r;
  r.green_strain = 0.5 * (F.transpose() * F - Eigen::Matrix2d::Identity());
  r.second_stress = plane_stress(C, r.green_strain);
  const double volume = e.reference_area * t;
  r.energy = 0.5 * volume * (r.second_stress.array() * r.green_strain.array()).sum();
  r.force = element_nodal_forces(e, t, F, r.second_stress);
  return r;
}

Eigen::Matrix<double, 9, 9> svk_tangent(const SvkTriangle& e, const Eigen::Matrix3d& C, double t,
                                        const std::array<Eigen::Vector3d, 3>& x) {
  const Matrix32 F = deformation_gradient(e, x);
  const Eigen::Matrix2d S = plane_stress(C, 0.5 * (F.transpose() * F - Eigen::Matrix2d::Identity()));
  const double volume = e.reference_area * t;
  Eigen::Matrix<double, 9, 9> K;
  for (int node = 0; node < 3; ++node) {
    for (int axis = 0; axis < 3; ++axis) {
      Matrix32 dDs = Matrix32::Zero();  // edges change by +-e_axis when a node moves
      if (node == 0) dDs.row(axis).setConstant(-1.0);
      else dDs(axis, node - 1) = 1.0;
      const Matrix32 dF = dDs * e.inverse_reference_edges;
      const Eigen::Matrix2d dE = 0.5 * (dF.transpose() * F + F.transpose() * dF);
      const Matrix32 dP = dF * S + F * plane_stress(C, dE);
      const auto df = nodal_forces(-volume * dP * e.inverse_reference_edges.transpose());
      for (int k = 0; k < 3; ++k) K.block<3, 1>(3 * k, 3 * node + axis) = -df[k];
    }
  }
  return K;
}

double svk_critical_time_step(const std::array<Eigen::Vector3d, 3>& x, double E, double nu, double rho) {
  const double twice_area = (x[1] - x[0]).cross(x[2] - x[0]).norm();
  const double longest = std::max({(x[1] - x[0]).norm(), (x[2] - x[1]).norm(), (x[0] - x[2]).norm()});
  const double altitude = twice_area / longest;
  return altitude / std::sqrt(E / (rho * (1.0 - nu * nu)));
}

}  // namespace flexmem::fem
