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
// the message points to the area term and the FEM model for larger nu. With `area_term`:
// -1 < nu < 0.5 (dem/area_term.hpp).
void validate_ball_membrane(double youngs_modulus, double poisson_ratio, double thickness, bool area_term = false);

// With the area term (docs/area_term.md), on the equilateral lattice: the normal stiffness of
// an interior bond, Kn = 4 mu t / sqrt(3) = 2 E t / (sqrt(3) (1 + nu)), Ks = 0 (N/m); a boundary
// bond (one triangle) gets half of it.
double area_model_normal_stiffness(double youngs_modulus, double poisson_ratio, double thickness);
// The area stiffness k_A = (lambda_2 - mu) t = E t (3 nu - 1) / (2 (1 - nu^2)), N/m: energy
// k_A (A - A0)^2 / (2 A0) per triangle; negative for nu < 1/3.
double area_stiffness(double youngs_modulus, double poisson_ratio, double thickness);

// Eq. 22 (with the (2,2) entry E/(1-nu^2), see docs/paper_errata.md): plane-stress C, Pa.
PlaneElasticity plane_stress_elasticity(double youngs_modulus, double poisson_ratio);

// Eq. 16 summed numerically over the six bonds of a hexagonal unit cell of bond length
// `bond_length`, the lattice rotated by `orientation` (rad) in its plane; Pa (divided by t).
// Uses the cell area (sqrt(3)/2) L^2 (Eq. 12 with L = 2r).
// `area_stiffness` adds the area term of the cell's two triangles, its area change summed from
// the area gradient of each triangle's nodes under the strain (not a closed form).
PlaneElasticity lattice_elasticity(double normal_stiffness, double shear_stiffness, double thickness,
                                   double bond_length, double orientation = 0.0, double area_stiffness = 0.0);

// Eq. 3 for one bond of a lattice under uniform strain `strain` (Voigt, engineering shear):
// 1/2 (Kn du_n^2 + Ks du_s^2) with du = eps . (L n), J. (Eq. 3 carries 1/4 per cell because
// each bond is shared by two cells.)
double bond_energy_uniform_strain(double normal_stiffness, double shear_stiffness, const Eigen::Vector2d& bond,
                                  const Eigen::Vector3d& strain);

}  // namespace flexmem::dem
