#include "fem/membrane_material.hpp"

#include <cmath>

#include "core/validate_value.hpp"

namespace flexmem::fem {

void validate(const MembraneMaterial& m) {
  const char* what = "membrane material";
  require_positive(what, "youngs", m.youngs_modulus, "Pa");
  require_positive(what, "thickness", m.thickness, "m");
  if (!std::isfinite(m.poisson_ratio) || m.poisson_ratio <= -1.0 || m.poisson_ratio > 0.5) {
    reject(what, "poisson", m.poisson_ratio, "", "in (-1, 0.5] for the continuum (FEM) membrane");
  }
}

Eigen::Matrix3d plane_stress_matrix(double E, double nu) {
  const double f = E / (1.0 - nu * nu);
  Eigen::Matrix3d C;  // Eq. 22 with the (2,2) entry E/(1-nu^2) (docs/paper_errata.md)
  C << f, f * nu, 0.0, f * nu, f, 0.0, 0.0, 0.0, f * (1.0 - nu) / 2.0;
  return C;
}

Eigen::Matrix3d bending_rigidity_matrix(const MembraneMaterial& m) {
  const double t = m.thickness;
  return plane_stress_matrix(m.youngs_modulus, m.poisson_ratio) * (t * t * t / 12.0);
}

}  // namespace flexmem::fem
