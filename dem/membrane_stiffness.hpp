#pragma once
// Strain-energy equivalence between the bonded-ball hexagonal lattice and a continuum
// membrane (paper §4): bond stiffnesses from (E, nu, t) and the lattice elasticity
// computed by summing Eq. 16 over the six bonds of a unit cell.
#include <Eigen/Core>

namespace flexmem::dem {

// In-plane elasticity of a membrane in Voigt form [eps11, eps22, gamma12] -> [N11, N22, N12]
// per unit thickness (Pa), i.e. sigma = C eps.
using PlaneElasticity = Eigen::Matrix3d;

// Eq. 25: Kn = E t / (sqrt(3) (1 - nu)), N/m. Throws flexmem::Error for bad input.
double normal_stiffness(double youngs_modulus, double poisson_ratio, double thickness);

// Eq. 25: Ks = E t (1 - 3 nu) / (sqrt(3) (1 - nu^2)), N/m; rejects nu > 1/3 (Ks < 0).
double shear_stiffness(double youngs_modulus, double poisson_ratio, double thickness);

// Throws flexmem::Error unless E > 0, t > 0 and -1 < nu <= 1/3 (the ball lattice's range);
// the message points to the FEM model for larger nu.
void validate_ball_membrane(double youngs_modulus, double poisson_ratio, double thickness);

// Eq. 22 (with the (2,2) entry E/(1-nu^2), see docs/paper_errata.md): plane-stress C, Pa.
PlaneElasticity plane_stress_elasticity(double youngs_modulus, double poisson_ratio);

// Eq. 16 summed numerically over the six bonds of a hexagonal unit cell of bond length
// `bond_length`, the lattice rotated by `orientation` (rad) in its plane; Pa (divided by t).
// Uses the cell area (sqrt(3)/2) L^2 (Eq. 12 with L = 2r).
PlaneElasticity lattice_elasticity(double normal_stiffness, double shear_stiffness, double thickness,
                                   double bond_length, double orientation = 0.0);

// Eq. 3 for one bond of a lattice under uniform strain `strain` (Voigt, engineering shear):
// 1/2 (Kn du_n^2 + Ks du_s^2) with du = eps . (L n), J. (Eq. 3 carries 1/4 per cell because
// each bond is shared by two cells.)
double bond_energy_uniform_strain(double normal_stiffness, double shear_stiffness, const Eigen::Vector2d& bond,
                                  const Eigen::Vector3d& strain);

}  // namespace flexmem::dem
