#pragma once
// Total-Lagrangian constant-strain triangle with a St Venant-Kirchhoff plane-stress
// material, for the explicit dynamic membrane: exact under large rotations, and equal to
// the linear CST for small displacements. At large stretch it stiffens (fem/membrane_law.hpp
// has the Biot law, linear in the stretch, for comparison).
#include <Eigen/Core>
#include <array>

namespace flexmem::fem {

// Reference data of one element, fixed at installation.
struct SvkTriangle {
  Eigen::Matrix2d inverse_reference_edges;  // Dm^-1, Dm = in-plane [X1 - X0, X2 - X0]
  double reference_area = 0.0;              // m^2
};

// Throws flexmem::Error for a degenerate triangle.
SvkTriangle make_svk_triangle(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1, const Eigen::Vector3d& X2);

struct SvkResponse {
  double energy = 0.0;                  // J, A0 t W(E)
  std::array<Eigen::Vector3d, 3> force;  // N, internal nodal forces -dEnergy/dx
  Eigen::Matrix2d green_strain;          // E = (F^T F - I) / 2
  Eigen::Matrix2d second_stress;         // S (second Piola-Kirchhoff), Pa
};

// In-plane deformation gradient F = Ds Dm^-1 (3 x 2) of the element at current positions x.
Eigen::Matrix<double, 3, 2> deformation_gradient(const SvkTriangle& element, const std::array<Eigen::Vector3d, 3>& x);

// Plane-stress law on a symmetric 2 x 2 strain measure: `elasticity` applied on [X11, X22, 2 X12].
Eigen::Matrix2d plane_stress(const Eigen::Matrix3d& elasticity, const Eigen::Matrix2d& strain);

// Internal nodal forces -dEnergy/dx of an element whose first Piola-Kirchhoff stress is F S.
std::array<Eigen::Vector3d, 3> element_nodal_forces(const SvkTriangle& element, double thickness,
                                                    const Eigen::Matrix<double, 3, 2>& F,
                                                    const Eigen::Matrix2d& second_stress);

// `elasticity`: plane-stress matrix on [E11, E22, 2 E12] (fem/membrane_material.hpp).
SvkResponse svk_response(const SvkTriangle& element, const Eigen::Matrix3d& elasticity, double thickness,
                         const std::array<Eigen::Vector3d, 3>& x);

// Tangent stiffness d(-force)/dx (9 x 9, node-major), for implicit use and consistency tests.
Eigen::Matrix<double, 9, 9> svk_tangent(const SvkTriangle& element, const Eigen::Matrix3d& elasticity,
                                        double thickness, const std::array<Eigen::Vector3d, 3>& x);

// Stable explicit step of one element: smallest altitude over the membrane wave speed
// sqrt(E / (rho (1 - nu^2))), s.
double svk_critical_time_step(const std::array<Eigen::Vector3d, 3>& x, double youngs_modulus, double poisson_ratio,
                              double density);

}  // namespace flexmem::fem
