#include "triaxial/membrane_axial_force.hpp"

#include <limits>
#include <string>

#include "core/error.hpp"

namespace flexmem::triaxial {

MembraneAxialForce membrane_axial_force(const std::vector<Eigen::Vector3d>& nodes,
                                        const std::vector<Eigen::Vector3d>& force_on_nodes, double mid_z) {
  if (nodes.size() != force_on_nodes.size())
    throw Error("membrane axial force: " + std::to_string(nodes.size()) + " nodes but " +
                std::to_string(force_on_nodes.size()) + " contact forces");
  if (nodes.empty()) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  MembraneAxialForce out;
  for (std::size_t k = 0; k < nodes.size(); ++k) (nodes[k].z() >= mid_z ? out.upper : out.lower) -= force_on_nodes[k].z();
  return out;
}

}  // namespace flexmem::triaxial
