#pragma once
// Linear elastic, isotropic membrane / thin-shell material (plane stress).
#include <Eigen/Core>

namespace flexmem::fem {

struct MembraneMaterial {
  double youngs_modulus = 1.25e6;  // Pa, E
  double poisson_ratio = 0.2;      // nu, -1 < nu <= 0.5
  double thickness = 3e-4;         // m, t
};

// Throws flexmem::Error unless E > 0, t > 0 and -1 < nu <= 0.5.
void validate(const MembraneMaterial& material);

// Plane-stress elasticity [eps_xx, eps_yy, gamma_xy] -> [sigma_xx, sigma_yy, sigma_xy], Pa (Eq. 22).
Eigen::Matrix3d plane_stress_matrix(double youngs_modulus, double poisson_ratio);

// Bending rigidity matrix D (E t^3 / 12 (1 - nu^2)) times the plane-stress pattern, N m.
Eigen::Matrix3d bending_rigidity_matrix(const MembraneMaterial& material);

}  // namespace flexmem::fem
