#include "dem/triaxial_strains.hpp"

#include <cmath>
#include <string>

#include "meshes/error.hpp"

namespace flexmem::dem {

namespace {
void require_positive(double value, const char* name, const char* unit) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw Error(std::string(name) + " = " + std::to_string(value) + " " + unit + " must be finite and > 0");
  }
}
}  // namespace

double axial_strain(double initial_height, double height) {
  require_positive(initial_height, "initial height H0", "m");
  require_positive(height, "height H", "m");
  return std::log(initial_height / height);  // Eq. 30
}

double volumetric_strain(double initial_volume, double volume) {
  require_positive(initial_volume, "initial volume V0", "m^3");
  require_positive(volume, "volume V", "m^3");
  return std::log(initial_volume / volume);  // Eq. 31
}

double height_at_axial_strain(double initial_height, double axial_strain) {
  require_positive(initial_height, "initial height H0", "m");
  return initial_height * std::exp(-axial_strain);  // Eq. 30 solved for H
}

}  // namespace flexmem::dem
