#pragma once
// Spheres as structure-of-arrays: one std::vector per field, index = particle id.
// Ids are stable: the engine never reorders particles (the membrane layer refers to them).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace flexmem::dem {

using Vec3 = Eigen::Vector3d;

// Per-degree-of-freedom fixity bits (Particles::fixity). A fixed dof moves with the
// prescribed (angular) velocity; forces on it are still computed and reported.
enum Dof : std::uint8_t {
  fix_x = 1, fix_y = 2, fix_z = 4,      // translation, Cartesian
  fix_rx = 8, fix_ry = 16, fix_rz = 32, // rotation
  fix_radial = 64,                      // translation along e_r of DemConfig::radial_axis (cylindrical)
  fix_translation = fix_x | fix_y | fix_z,
  fix_rotation = fix_rx | fix_ry | fix_rz,
  fix_all = fix_translation | fix_rotation,
};

struct Particles {
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s
  std::vector<Vec3> force;             // N, total force of the last evaluation (contacts+bonds+walls+gravity+external)
  std::vector<Vec3> torque;            // N m
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg, inertial mass (density-scaled)
  std::vector<double> inertia;         // kg m^2, 0.4 m r^2 (solid sphere, density-scaled)
  std::vector<int> material;           // index into DemSystem materials
  std::vector<std::uint8_t> fixity;    // Dof bits
  std::vector<Vec3> prescribed_velocity;          // m/s, used for fixed translational dofs
                                                  // (for fix_radial: its component along e_r)
  std::vector<Vec3> prescribed_angular_velocity;  // rad/s, used for fixed rotational dofs
  std::vector<Vec3> external_force;    // N, user load added every step (e.g. membrane pressure, Eq. 27)
  std::vector<Vec3> external_torque;   // N m

  int size() const { return static_cast<int>(position.size()); }
  // Appends one particle with zero force/fixity/external load; returns its id.
  int push_back(const Vec3& x, const Vec3& v, const Vec3& w, double radius, double mass,
                double inertia, int material);
};

}  // namespace flexmem::dem
