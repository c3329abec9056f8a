#include "fem/membrane_law.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "core/error.hpp"

namespace flexmem::fem {

const std::vector<std::string>& membrane_law_names() {
  static const std::vector<std::string> names{"svk", "biot"};
  return names;
}

MembraneLaw membrane_law(const std::string& name) {
  if (name == "svk") return MembraneLaw::svk;
  if (name == "biot") return MembraneLaw::biot;
  std::string choices;
  for (const std::string& n : membrane_law_names()) choices += (choices.empty() ? "\"" : ", \"") + n + "\"";
  throw Error("FEM membrane law \"" + name + "\": not one of " + choices);
}

SvkResponse biot_response(const SvkTriangle& e, const Eigen::Matrix3d& C, double t, const std::array<Eigen::Vector3d, 3>& x) {
  const Eigen::Matrix<double, 3, 2> F = deformation_gradient(e, x);
  const Eigen::Matrix2d right = F.transpose() * F;
  // Square root of a 2 x 2 symmetric positive definite matrix: (C + sqrt(det C) I) / sqrt(tr C + 2 sqrt(det C)).
  const double root_det = std::sqrt(right.determinant());
  const Eigen::Matrix2d U = (right + root_det * Eigen::Matrix2d::Identity()) / std::sqrt(right.trace() + 2.0 * root_det);
  const Eigen::Matrix2d B = U - Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d T = plane_stress(C, B);
  SvkResponse r;
  r.green_strain = 0.5 * (right - Eigen::Matrix2d::Identity());
  // T is coaxial with U (isotropic law), so S = U^-1 T is symmetric; symmetrised against round-off.
  const Eigen::Matrix2d S = U.inverse() * T;
  r.second_stress = 0.5 * (S + S.transpose());
  const double volume = e.reference_area * t;
  r.energy = 0.5 * volume * (T.array() * B.array()).sum();
  r.force = element_nodal_forces(e, t, F, r.second_stress);
  return r;
}

}  // namespace flexmem::fem
