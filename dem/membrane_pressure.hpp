#pragma once
// Confining pressure on a triangulated membrane as consistent nodal forces (Eq. 27):
// each triangle's pressure force -p S n is shared equally by its three nodes, recomputed
// from the current node positions (follower load).
#include <Eigen/Core>
#include <array>
#include <vector>

namespace flexmem::dem {

// Forces on every node from pressure `confining_stress` (Pa, positive = pushes against the
// triangle normals, i.e. towards the axis for outward-oriented meshes) acting on all triangles.
// positions.size() is the node count; the result has the same size.
std::vector<Eigen::Vector3d> membrane_pressure_forces(const std::vector<std::array<int, 3>>& triangles,
                                                      const std::vector<Eigen::Vector3d>& positions,
                                                      double confining_stress);

// Adds the forces of the selected triangles only (e.g. those between the platens) to `forces`.
void add_membrane_pressure_forces(const std::vector<std::array<int, 3>>& triangles,
                                  const std::vector<int>& selected_triangles,
                                  const std::vector<Eigen::Vector3d>& positions, double confining_stress,
                                  std::vector<Eigen::Vector3d>& forces);

// Area vector S n of one triangle (right-hand rule on its node order), m^2.
Eigen::Vector3d triangle_area_vector(const std::array<int, 3>& triangle, const std::vector<Eigen::Vector3d>& positions);

}  // namespace flexmem::dem
