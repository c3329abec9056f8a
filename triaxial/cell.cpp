#include "triaxial/cell.hpp"

#include <cmath>

#include "dem/membrane_stiffness.hpp"
#include "triaxial/run_detail.hpp"

namespace flexmem::triaxial {

void update_wall_geometry(dem::DemSystem& d, const TriaxialCell& c) {
  const double area = M_PI * wall_radius(d, c) * wall_radius(d, c);
  d.plane_wall(c.bottom).area = area;
  d.plane_wall(c.top).area = area;
  d.cylinder_wall(c.cylinder).height = top_z(d, c) - bottom_z(d, c);
}

dem::LinearContactParams set_membrane_self_contact(dem::DemSystem& d, const TriaxialCase& c, int membrane_material) {
  const MembraneParameters& mp = c.membrane;
  const int id = membrane_material;
  // Non-bonded balls touch where the membrane drapes into the surface voids or wrinkles (T1: ~20
  // pairs), found on the membrane's own grid (dem/system_lattice.cpp). Frictionless: a fold slides on itself.
  dem::LinearContactParams self;
  if (mp.poisson >= 0.5) {
    d.set_no_contact(id, id);  // nu = 0.5: no ball membrane (never used)
    return self;
  }
  if (mp.self_contact == "particle") {
    // As stiff as a sphere on the membrane: the bonds' stiffness lets the sphere behind a fold push
    // one layer through the other at sigma_3 = 100 kPa (docs/membrane_self_contact.md).
    self.normal_stiffness = mp.contact_normal_stiffness;
    self.normal_damping_ratio = mp.contact_damping_ratio;
  } else if (mp.poisson > 1.0 / 3.0) {
    self.normal_stiffness = dem::area_model_normal_stiffness(mp.young_modulus, mp.poisson, mp.thickness);  // docs/area_term.md
  } else {
    // The paper's linear contact-bond model: an unbonded pair of membrane balls has the bonds' stiffnesses (Eq. 25).
    self.normal_stiffness = dem::normal_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    self.shear_stiffness = dem::shear_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
  }
  d.set_contact(id, id, self);
  return self;
}

int add_membrane_material(dem::DemSystem& d, const TriaxialCase& c, const TriaxialCell& cell) {
  const MembraneParameters& mp = c.membrane;
  dem::Material membrane;
  membrane.density = mp.density;
  membrane.local_damping = mp.local_damping;
  const int id = d.add_material(membrane);
  d.set_contact(id, cell.mat_specimen,
                triaxial_detail::linear_law(mp.contact_normal_stiffness, mp.contact_shear_stiffness, mp.contact_friction,
                                            mp.contact_damping_ratio));
  set_membrane_self_contact(d, c, id);
  d.set_no_contact(id, cell.mat_platen);  // §5.1: membrane-platen contacts off
  d.set_no_contact(id, cell.mat_cylinder);
  return id;
}

}  // namespace flexmem::triaxial
