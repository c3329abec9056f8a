#pragma once
// Axial force a membrane exerts on the specimen through its contacts, on each half of it. A
// frictionless smooth membrane pushes along its surface normal, nearly radially; a lattice of
// balls pushes along the lines between ball and particle centres, which tilt wherever a particle
// sits between balls. Whatever axial force the membrane puts on the particles is load that the
// platen forces no longer measure at mid-height: for the particles above mid-height,
// N_mid = F_top - upper, and below it N_mid = F_bottom + lower.
#include <Eigen/Core>
#include <vector>

namespace flexmem::triaxial {

struct MembraneAxialForce {
  double upper = 0.0;  // N, z-force on the specimen from the nodes at or above mid-height (+ = up)
  double lower = 0.0;  // N, from the nodes below it
};

// `force_on_nodes`: the force the specimen exerts on each node through contact (the membrane
// pushes back with its negative). Both NaN when there are no nodes (no membrane). Throws
// flexmem::Error when the two lists differ in length.
MembraneAxialForce membrane_axial_force(const std::vector<Eigen::Vector3d>& nodes,
                                        const std::vector<Eigen::Vector3d>& force_on_nodes, double mid_z);

}  // namespace flexmem::triaxial
