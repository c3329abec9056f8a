#pragma once
// The membrane's large-strain elastic law, for the explicit FEM membrane. Both laws are the
// linear plane-stress material of fem/membrane_material at small strain; they differ once the
// stretches are large (a membrane pressed into the surface voids of a specimen stretches by
// 10-30 %):
//   svk:  St Venant-Kirchhoff, S = C : E with the Green strain E = (F^T F - I) / 2: stiffens in
//         stretch (uniaxial nominal stress E lambda (lambda^2 - 1) / 2);
//   biot: T = C : (U - I) with the stretch U = sqrt(F^T F) and P = R T: nominal stress linear in
//         the stretch (uniaxial E (lambda - 1)), as the linear springs of a bonded-ball lattice.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "fem/membrane_svk.hpp"

namespace flexmem::fem {

enum class MembraneLaw { svk, biot };

// "svk" / "biot"; throws flexmem::Error naming the value and the choices.
MembraneLaw membrane_law(const std::string& name);
const std::vector<std::string>& membrane_law_names();

// Biot-law triangle on the SVK triangle's reference data: energy A0 t W, forces -dEnergy/dx, the
// Green strain and the second Piola-Kirchhoff stress S = U^-1 T (so P = F S as for SVK).
SvkResponse biot_response(const SvkTriangle& element, const Eigen::Matrix3d& elasticity, double thickness,
                          const std::array<Eigen::Vector3d, 3>& x);

inline SvkResponse membrane_response(MembraneLaw law, const SvkTriangle& element, const Eigen::Matrix3d& elasticity,
                                     double thickness, const std::array<Eigen::Vector3d, 3>& x) {
  return law == MembraneLaw::biot ? biot_response(element, elasticity, thickness, x)
                                  : svk_response(element, elasticity, thickness, x);
}

}  // namespace flexmem::fem
