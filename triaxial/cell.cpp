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

int add_membrane_material(dem::DemSystem& d, const TriaxialCase& c, const TriaxialCell& cell) {
  const MembraneParameters& mp = c.membrane;
  dem::Material membrane;
  membrane.density = mp.density;
  membrane.local_damping = mp.local_damping;
  const int id = d.add_material(membrane);
  d.set_contact(id, cell.mat_specimen,
                triaxial_detail::linear_law(mp.contact_normal_stiffness, mp.contact_shear_stiffness, mp.contact_friction,
                                            mp.contact_damping_ratio));
  if (mp.poisson > 1.0 / 3.0 && mp.poisson < 0.5) {
    dem::LinearContactParams self;  // as soft as the area-term model's bonds (docs/area_term.md)
    self.normal_stiffness = dem::area_model_normal_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    d.set_contact(id, id, self);
  } else if (mp.poisson <= 1.0 / 3.0) {
    // Non-bonded membrane balls touch where the membrane drapes into the surface voids (T1: ~20 pairs):
    // kept: found on the membrane's own grid, listed with its pairs (dem/system_lattice.cpp); as soft as the bonds.
    dem::LinearContactParams self;
    self.normal_stiffness = dem::normal_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    self.shear_stiffness = dem::shear_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    d.set_contact(id, id, self);
  } else {
    d.set_no_contact(id, id);  // nu = 0.5: no ball membrane (never used)
  }
  d.set_no_contact(id, cell.mat_platen);  // §5.1: membrane-platen contacts off
  d.set_no_contact(id, cell.mat_cylinder);
  return id;
}

}  // namespace flexmem::triaxial
