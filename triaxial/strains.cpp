#include "triaxial/strains.hpp"

#include <cmath>

#include "core/validate_value.hpp"

namespace flexmem::triaxial {

double axial_strain(double initial_height, double height) {
  require_positive("triaxial strain", "initial height H0", initial_height, "m");
  require_positive("triaxial strain", "height H", height, "m");
  return std::log(initial_height / height);  // Eq. 30
}

double volumetric_strain(double initial_volume, double volume) {
  require_positive("triaxial strain", "initial volume V0", initial_volume, "m^3");
  require_positive("triaxial strain", "volume V", volume, "m^3");
  return std::log(initial_volume / volume);  // Eq. 31
}

double height_at_axial_strain(double initial_height, double axial_strain) {
  require_positive("triaxial strain", "initial height H0", initial_height, "m");
  return initial_height * std::exp(-axial_strain);  // Eq. 30 solved for H
}

}  // namespace flexmem::triaxial
