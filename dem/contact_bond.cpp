#include "dem/contact_bond.hpp"

#include "core/validate_value.hpp"

namespace flexmem::dem {

void validate(const BondParams& p, const std::string& what) {
  require_positive(what, "normal_stiffness", p.normal_stiffness, "N/m");
  require_non_negative(what, "shear_stiffness", p.shear_stiffness, "N/m");
  if (std::isnan(p.normal_strength) || !(p.normal_strength > 0.0))
    reject(what, "normal_strength", p.normal_strength, "N", "> 0 (infinity: unbreakable)");
  if (std::isnan(p.shear_strength) || !(p.shear_strength > 0.0))
    reject(what, "shear_strength", p.shear_strength, "N", "> 0 (infinity: unbreakable)");
  require_ratio(what, "normal_damping_ratio", p.normal_damping_ratio);
  require_ratio(what, "shear_damping_ratio", p.shear_damping_ratio);
}

}  // namespace flexmem::dem
