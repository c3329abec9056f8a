#include "dem/membrane_pressure.hpp"

#include <Eigen/Geometry>
#include <string>

#include "core/error.hpp"

namespace flexmem::dem {

namespace {

void check_triangle(const std::array<int, 3>& t, std::size_t node_count) {
  for (int v : t) {
    if (v < 0 || static_cast<std::size_t>(v) >= node_count) {
      throw Error("membrane pressure: triangle node " + std::to_string(v) + " is outside 0.." +
                  std::to_string(node_count) + " (node positions)");
    }
  }
}

void add_triangle_force(const std::array<int, 3>& t, const std::vector<Eigen::Vector3d>& x, double p,
                        std::vector<Eigen::Vector3d>& forces) {
  // Eq. 27: each node takes a third of -p S n (minus: pressure acts against the outward normal).
  const Eigen::Vector3d share = (-p / 3.0) * triangle_area_vector(t, x);
  for (int v : t) forces[v] += share;
}

}  // namespace

Eigen::Vector3d triangle_area_vector(const std::array<int, 3>& t, const std::vector<Eigen::Vector3d>& x) {
  return 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
}

std::vector<Eigen::Vector3d> membrane_pressure_forces(const std::vector<std::array<int, 3>>& triangles,
                                                      const std::vector<Eigen::Vector3d>& positions,
                                                      double confining_stress) {
  std::vector<Eigen::Vector3d> forces(positions.size(), Eigen::Vector3d::Zero());
  for (const auto& t : triangles) {
    check_triangle(t, positions.size());
    add_triangle_force(t, positions, confining_stress, forces);
  }
  return forces;
}

void add_membrane_pressure_forces(const std::vector<std::array<int, 3>>& triangles,
                                  const std::vector<int>& selected_triangles,
                                  const std::vector<Eigen::Vector3d>& positions, double confining_stress,
                                  std::vector<Eigen::Vector3d>& forces) {
  if (forces.size() != positions.size()) {
    throw Error("membrane pressure: " + std::to_string(forces.size()) + " force entries for " +
                std::to_string(positions.size()) + " nodes");
  }
  for (int k : selected_triangles) {
    if (k < 0 || static_cast<std::size_t>(k) >= triangles.size()) {
      throw Error("membrane pressure: selected triangle " + std::to_string(k) + " is outside 0.." +
                  std::to_string(triangles.size()));
    }
    check_triangle(triangles[k], positions.size());
    add_triangle_force(triangles[k], positions, confining_stress, forces);
  }
}

}  // namespace flexmem::dem
