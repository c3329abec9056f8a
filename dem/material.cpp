#include "dem/material.hpp"

#include "core/validate_value.hpp"

namespace flexmem::dem {

void validate(const Material& m, const std::string& what) {
  require_positive(what, "density", m.density, "kg/m^3");
  require_positive(what, "density_scale", m.density_scale, "");
  require_ratio(what, "local_damping", m.local_damping);
}

}  // namespace flexmem::dem
