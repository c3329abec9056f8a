#pragma once
// Fields on the membrane mesh for the snapshots, the same for every membrane (bonded balls or FEM):
// node displacements, each triangle's in-plane Green-Lagrange strains against its installed shape
// and the plane-stress tension of the membrane's material (E, nu, t, large-strain law), and the contact pressure the
// specimen exerts on each node. Geometry only: the boundary hands in its nodes and contact forces.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "fem/membrane_law.hpp"
#include "fem/membrane_material.hpp"

namespace flexmem::triaxial {

struct MembraneFields {
  // Per node.
  std::vector<Eigen::Vector3d> displacement_install;  // m, since installation
  std::vector<Eigen::Vector3d> displacement_shear;    // m, since the start of shear (empty before)
  std::vector<double> contact_pressure;               // Pa, outward normal contact force over the node's area
  std::vector<Eigen::Vector3d> contact_force;         // N, the membrane's contact force on the specimen (its z sums to
                                                      // the history's membrane_axial_force_* columns)
  // Per triangle: principal and cylinder-frame (hoop, axial) Green-Lagrange strains E = (F^T F - I) / 2,
  // and tension t S (second Piola-Kirchhoff stress resultant, plane stress), N/m.
  std::vector<double> strain_major, strain_minor, strain_hoop, strain_axial;
  std::vector<double> tension_major, tension_minor, tension_hoop, tension_axial;
};

// `reference`: installed (stress-free) nodes; `shear_start`: nodes at the start of shear (empty: not
// sheared yet); `contact_force`: N per node, specimen on membrane (empty: none known). Throws
// flexmem::Error if the node arrays differ in size or a reference triangle is degenerate.
MembraneFields membrane_fields(const std::vector<std::array<int, 3>>& triangles, const std::vector<Eigen::Vector3d>& reference,
                               const std::vector<Eigen::Vector3d>& shear_start, const std::vector<Eigen::Vector3d>& current,
                               const std::vector<Eigen::Vector3d>& contact_force, const fem::MembraneMaterial& material,
                               fem::MembraneLaw law = fem::MembraneLaw::svk);

}  // namespace flexmem::triaxial
