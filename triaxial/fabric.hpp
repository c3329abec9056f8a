#pragma once
// Contact-network measures of a granular specimen: fabric tensor (Eq. 32) and its principal
// values, anisotropy degree a (Eq. 42), normal-force PDF normalised by the mean (Fig. 10)
// and coordination numbers.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace flexmem::triaxial {

// Eq. 32: phi_ij = (1/Nc) sum n_i n_j over contact normals (each normalised here; the sign of
// a normal does not matter). Throws flexmem::Error for no normals or a zero/non-finite normal.
Eigen::Matrix3d fabric_tensor(const std::vector<Eigen::Vector3d>& normals);

struct PrincipalFabric {
  Eigen::Vector3d values;   // phi_1 >= phi_2 >= phi_3
  Eigen::Matrix3d vectors;  // column k is the direction of values[k]
};
PrincipalFabric principal_fabric(const Eigen::Matrix3d& fabric);

// Eq. 42 (least squares of Eq. 40 against Eq. 39, axis z): a = 15 D / (5 D - 8),
// D = phi_xx + phi_yy - 2 phi_zz. a > 0: normals gather along the axis.
double anisotropy_degree(const Eigen::Matrix3d& fabric);

// Eq. 39: the fabric tensor of the distribution Eq. 37 with anisotropy a (|a| < 3).
Eigen::Matrix3d fabric_of_anisotropy(double a);

struct ForcePdf {
  std::vector<double> bin_edges;  // f_n / <f_n>, bins + 1 edges from 0 to max_ratio
  std::vector<double> density;    // probability density of f_n / <f_n> (integrates to the fraction inside)
  double mean_force = 0.0;        // N, <f_n> over the compressive contacts
  int contacts = 0;               // compressive contacts counted (f_n > 0)
  int beyond = 0;                 // of those, with f_n / <f_n> > max_ratio
};

// Fig. 10: histogram of f_n / <f_n> over contacts with f_n > 0 (N), `bins` equal bins on
// [0, max_ratio]. Throws flexmem::Error for bins < 1, max_ratio <= 0 or no compressive contact.
ForcePdf normal_force_pdf(const std::vector<double>& normal_forces, int bins, double max_ratio);

struct CoordinationNumber {
  double mean = 0.0;        // contacts per particle: sum of every particle's contacts / particle count
  double mechanical = 0.0;  // the same over particles with >= 2 contacts (Thornton 2000: (2C - N1) / (N - N0 - N1))
  int rattlers = 0;         // particles with fewer than 2 contacts
};

// contacts: pairs of particle indices in [0, particle_count); a negative index is a boundary
// (wall or membrane) and counts one contact for the other particle only.
CoordinationNumber coordination_number(const std::vector<std::array<int, 2>>& contacts, int particle_count);

}  // namespace flexmem::triaxial
