#pragma once
// The triaxial cell in the engine: where the specimen's particles, materials, platens and rigid
// cylinder are (ids fixed at generation), and the cell geometry every stage and boundary reads.
#include "dem/system.hpp"
#include "triaxial/case.hpp"

namespace flexmem::triaxial {

struct TriaxialCell {
  int specimen = 0;  // specimen particles are ids [0, specimen)
  int mat_specimen = 0, mat_platen = 1, mat_cylinder = 2, mat_membrane = -1;
  int bottom = 0, top = 1, cylinder = 0;  // wall ids
  // m^2, pi R_cell^2 of the rigid cylinder when consolidation ended (0 before): A0 of the lab area
  // correction for every boundary of this specimen, and the platens' servo area of a membrane's release.
  double consolidated_area = 0.0;
};

inline double bottom_z(dem::DemSystem& d, const TriaxialCell& c) { return d.plane_wall(c.bottom).point.z(); }
inline double top_z(dem::DemSystem& d, const TriaxialCell& c) { return d.plane_wall(c.top).point.z(); }
inline double wall_radius(dem::DemSystem& d, const TriaxialCell& c) { return d.cylinder_wall(c.cylinder).radius; }

// Platen areas follow the cylinder radius, the cylinder's contact height the platen distance.
void update_wall_geometry(dem::DemSystem& d, const TriaxialCell& c);

// Membrane material and its contacts, added at generation for every boundary so that one
// consolidated specimen serves all (flexmem compare); the membrane balls join later. Returns its id.
int add_membrane_material(dem::DemSystem& d, const TriaxialCase& c, const TriaxialCell& cell);
// The contact of two non-bonded membrane balls (membrane.self_contact). Set again when the ball
// membrane is installed: a consolidated specimen serves cases that differ in this key. Returns the law.
dem::LinearContactParams set_membrane_self_contact(dem::DemSystem& d, const TriaxialCase& c, int membrane_material);

}  // namespace flexmem::triaxial
