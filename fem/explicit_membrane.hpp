#pragma once
// The FEM membrane for coupled dynamics: total-Lagrangian SVK triangles (fem/membrane_svk),
// lumped nodal masses rho t A / 3, optional mass scaling, mass-proportional viscous
// damping, prescribed-velocity nodes (clamped bands), integrated by velocity Verlet in
// the same three phases as the DEM step so one time loop can drive both:
//   begin_step(dt)  half kick with the last forces, drift;
//   compute_forces() internal forces at the new positions, plus external_force;
//   end_step(dt)    second half kick.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "fem/membrane_material.hpp"
#include "fem/membrane_svk.hpp"
#include "meshes/surface_mesh.hpp"

namespace flexmem::fem {

struct ExplicitMembraneParams {
  MembraneMaterial material;
  double density = 1000.0;      // kg/m^3, rho of the membrane material
  double mass_scaling = 1.0;    // >= 1, multiplies every nodal mass (raises the stable step)
  double damping_rate = 0.0;    // 1/s, alpha >= 0: damping force -alpha m v on every node
  // Cundall local damping in [0, 1): each force component is reduced by local_damping |F|
  // against the node's velocity, as for DEM balls (the bonded-ball membrane uses it too).
  double local_damping = 0.0;
  int threads = 0;              // OpenMP threads for the element forces; 0 = omp_get_max_threads()
};

// Everything that evolves, for checkpoints: put it back and the run continues bitwise.
struct ExplicitMembraneState {
  std::vector<Eigen::Vector3d> position, velocity, force, prescribed_velocity;
  std::vector<std::array<bool, 3>> prescribed;
};

// Throws flexmem::Error naming the parameter, value and range.
void validate(const ExplicitMembraneParams& params);

class ExplicitMembrane {
 public:
  // The reference (stress-free) configuration is `mesh` as given.
  ExplicitMembrane(const meshes::SurfaceMesh& mesh, const ExplicitMembraneParams& params);

  // The chosen Cartesian components of node `node` move with `velocity` from now on
  // (their own dynamics are ignored); the others stay free.
  void prescribe_velocity(int node, const Eigen::Vector3d& velocity, const std::array<bool, 3>& axes = {true, true, true});
  void release(int node);
  bool is_prescribed(int node, int axis) const { return is_prescribed_.at(node)[axis]; }

  ExplicitMembraneState state() const;
  // Throws flexmem::Error if the sizes do not match this mesh.
  void set_state(const ExplicitMembraneState& state);

  void begin_step(double dt);
  // Internal forces into force(), then adds external_force() and applies the local damping;
  // returns the strain energy, J.
  double compute_forces();
  void end_step(double dt);

  // Largest stable step over all elements, scaled by the mass scaling, s.
  double critical_time_step() const;

  const std::vector<Eigen::Vector3d>& positions() const { return x_; }
  std::vector<Eigen::Vector3d>& positions() { return x_; }
  const std::vector<Eigen::Vector3d>& velocities() const { return v_; }
  std::vector<Eigen::Vector3d>& velocities() { return v_; }
  const std::vector<Eigen::Vector3d>& force() const { return f_; }
  // Loads applied by the caller (contacts, pressure): cleared by begin_step.
  std::vector<Eigen::Vector3d>& external_force() { return external_; }
  const std::vector<double>& masses() const { return m_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  double kinetic_energy() const;
  // Throws flexmem::Error naming the element and its area ratio when a triangle has
  // collapsed (current area <= 1e-6 of the reference) or its nodes are not finite. A 3-D
  // membrane triangle passing through zero area is how it inverts; one turned over whole
  // is a rigid rotation (a fold or wrinkle), which folded_elements() counts instead.
  void check_elements(std::int64_t step) const;
  // Elements whose normal has turned more than 90 degrees from the reference normal.
  int folded_elements() const;

 private:
  ExplicitMembraneParams params_;
  Eigen::Matrix3d elasticity_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<SvkTriangle> elements_;
  std::vector<Eigen::Vector3d> reference_normal_;
  std::vector<Eigen::Vector3d> x_, v_, f_, external_, prescribed_;
  std::vector<double> m_;
  std::vector<std::array<bool, 3>> is_prescribed_;
  // Element forces are computed in parallel, then each node gathers its elements in element
  // order, as a serial scatter would: the same bits on any thread count.
  std::vector<int> node_row_, node_entry_;  // per node: 3 e + corner, ascending e
  std::vector<std::array<Eigen::Vector3d, 3>> element_force_;
  std::vector<double> element_energy_;
  int working_threads() const;
};

}  // namespace flexmem::fem
