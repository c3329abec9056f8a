#pragma once
// Logarithmic (Hencky) strains of a triaxial specimen, compression positive (Eqs. 30-31),
// and the stress invariants used with them.
namespace flexmem::triaxial {

// Eq. 30: eps_1 = ln(H0 / H). Throws flexmem::Error unless both heights are > 0 (m).
double axial_strain(double initial_height, double height);

// Eq. 31: eps_v = ln(V0 / V). Throws flexmem::Error unless both volumes are > 0 (m^3).
double volumetric_strain(double initial_volume, double volume);

// Height reached after a log axial strain eps_1 from H0 (inverse of Eq. 30), m.
double height_at_axial_strain(double initial_height, double axial_strain);

// Deviator stress q = sigma_1 - sigma_3 and mean stress p = (sigma_1 + 2 sigma_3) / 3, Pa.
inline double deviator_stress(double sigma1, double sigma3) { return sigma1 - sigma3; }
inline double mean_stress(double sigma1, double sigma3) { return (sigma1 + 2.0 * sigma3) / 3.0; }

}  // namespace flexmem::triaxial
