#pragma once
// The FEM membrane for coupled dynamics: total-Lagrangian triangles, SVK (fem/membrane_svk) or
// the Biot law (fem/membrane_law),
// lumped nodal masses rho t A / 3, optional mass scaling, mass-proportional viscous
// damping, prescribed-velocity nodes (clamped bands), integrated by velocity Verlet in
// the same three phases as the DEM step so one time loop can drive both (with bending, the
// nodal rotations and spins ride along in the same three phases):
//   begin_step(dt)  half kick with the last forces, drift;
//   compute_forces() internal forces at the new positions, plus external_force;
//   end_step(dt)    second half kick.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "fem/corotated_dkt.hpp"
#include "fem/membrane_law.hpp"
#include "fem/membrane_material.hpp"
#include "fem/membrane_svk.hpp"
#include "meshes/surface_mesh.hpp"

namespace flexmem::fem {

struct ExplicitMembraneParams {
  MembraneMaterial material;
  MembraneLaw law = MembraneLaw::svk;  // large-strain law (fem/membrane_law.hpp); equal at small strain
  double density = 1000.0;      // kg/m^3, rho of the membrane material
  double mass_scaling = 1.0;    // >= 1, multiplies every nodal mass (raises the stable step)
  double damping_rate = 0.0;    // 1/s, alpha >= 0: damping force -alpha m v on every node
  // Cundall local damping in [0, 1): each force component is reduced by local_damping |F|
  // against the node's velocity, as for DEM balls (the bonded-ball membrane uses it too).
  double local_damping = 0.0;
  int threads = 0;              // OpenMP threads for the element forces; 0 = omp_get_max_threads()
  // DKT plate bending (fem/corotated_dkt) with nodal rotations and spins, rotary inertia from
  // dkt_rotary_inertia; off: translations only, the forces bit for bit those without it.
  bool bending = false;
};

// Everything that evolves, for checkpoints: put it back and the run continues bitwise.
struct ExplicitMembraneState {
  std::vector<Eigen::Vector3d> position, velocity, force, prescribed_velocity;
  std::vector<std::array<bool, 3>> prescribed;
  // With bending only (empty without): node rotations from the reference, spins (rad/s, global),
  // the last internal + external moments (N m), and whether a node's rotation is held.
  std::vector<Eigen::Quaterniond> rotation;
  std::vector<Eigen::Vector3d> spin, moment;
  std::vector<char> rotation_held;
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
  // With bending: node `node` keeps its present rotation (spin 0) until released (a clamp).
  void hold_rotation(int node, bool held = true);
  bool bending() const { return params_.bending; }
  bool is_prescribed(int node, int axis) const { return is_prescribed_.at(node)[axis]; }

  ExplicitMembraneState state() const;
  // Throws flexmem::Error if the sizes do not match this mesh.
  void set_state(const ExplicitMembraneState& state);

  void begin_step(double dt);
  // Internal forces into force(), then adds external_force() and applies the local damping;
  // returns the strain energy, J.
  double compute_forces();
  void end_step(double dt);

  // Largest stable step over all elements (with bending the smaller of the SVK estimate and the
  // DKT element bound of dkt_critical_time_step), scaled by the mass scaling, s.
  double critical_time_step() const;

  const std::vector<Eigen::Vector3d>& positions() const { return x_; }
  std::vector<Eigen::Vector3d>& positions() { return x_; }
  const std::vector<Eigen::Vector3d>& velocities() const { return v_; }
  std::vector<Eigen::Vector3d>& velocities() { return v_; }
  const std::vector<Eigen::Vector3d>& force() const { return f_; }
  // For a correction after compute_forces (the contacts' implicit dashpots); end_step reads it.
  std::vector<Eigen::Vector3d>& force() { return f_; }
  // Loads applied by the caller (contacts, pressure): cleared by begin_step.
  std::vector<Eigen::Vector3d>& external_force() { return external_; }
  const std::vector<double>& masses() const { return m_; }
  // With bending (empty without): rotary inertias (kg m^2), rotations, spins, internal + external moments.
  const std::vector<double>& rotary_inertias() const { return j_; }
  const std::vector<Eigen::Quaterniond>& rotations() const { return q_; }
  std::vector<Eigen::Quaterniond>& rotations() { return q_; }
  const std::vector<Eigen::Vector3d>& spins() const { return w_; }
  std::vector<Eigen::Vector3d>& spins() { return w_; }
  const std::vector<Eigen::Vector3d>& moments() const { return mom_; }
  // External moments (cleared by begin_step), N m.
  std::vector<Eigen::Vector3d>& external_moment() { return external_moment_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  // Translational plus (with bending) rotational kinetic energy, J.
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
  // On threads, element forces are computed in parallel, then each node gathers its elements in
  // element order; one thread scatters them in that order directly: the same bits on any count.
  std::vector<int> node_row_, node_entry_;  // per node: 3 e + corner, ascending e
  std::vector<std::array<Eigen::Vector3d, 3>> element_force_;
  std::vector<double> element_energy_;
  // Bending (empty without).
  std::vector<CorotatedDkt> bending_;
  std::vector<double> j_, bending_step_;  // per node; per element (unscaled masses)
  std::vector<Eigen::Quaterniond> q_;
  std::vector<Eigen::Vector3d> w_, mom_, external_moment_;
  std::vector<char> rotation_held_;
  std::vector<std::array<Eigen::Vector3d, 3>> element_moment_;
  int working_threads() const;
};

}  // namespace flexmem::fem
