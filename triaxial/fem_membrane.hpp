#pragma once
// The FEM membrane as the lateral boundary of the triaxial test (boundary = "fem"): the
// explicit SVK membrane (fem/explicit_membrane) on the hex cylinder mesh, coupled to the
// specimen by sphere-triangle contacts in one time loop (coupling/coupled_membrane_system),
// with the Eq. 27 follower pressure and the clamped bands of the procedure (paper §5.1).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "coupling/coupled_membrane_system.hpp"
#include "coupling/membrane_contact.hpp"
#include "dem/system.hpp"
#include "fem/explicit_membrane.hpp"
#include "meshes/surface_mesh.hpp"

namespace flexmem::triaxial {

// Everything a checkpoint needs to rebuild the boundary and continue bitwise.
struct FemMembraneCheckpoint {
  std::vector<Eigen::Vector3d> reference;  // stress-free node positions (the installed mesh)
  fem::ExplicitMembraneState membrane;
  coupling::MembraneContactState contacts;
  coupling::CoupledMembraneState coupled;
  std::vector<Eigen::Vector3d> pressure_forces;  // N per node, the last Eq. 27 update
};

class TriaxialFemMembrane {
 public:
  // Keeps a reference to `dem` and registers its force contributor "membrane contacts".
  TriaxialFemMembrane(dem::DemSystem& dem, const meshes::SurfaceMesh& reference, const fem::ExplicitMembraneParams& params,
                      const coupling::MembraneContactParams& contact, double max_particle_radius);
  TriaxialFemMembrane(const TriaxialFemMembrane&) = delete;
  TriaxialFemMembrane& operator=(const TriaxialFemMembrane&) = delete;

  void step(double dt) { coupled_.step(dt); }
  // min(DEM, membrane elements, sphere-membrane contact), s.
  double critical_time_step() { return coupled_.critical_time_step(); }

  const std::vector<Eigen::Vector3d>& positions() const { return membrane_.positions(); }
  const fem::ExplicitMembrane& membrane() const { return membrane_; }
  int node_count() const { return static_cast<int>(membrane_.positions().size()); }

  void hold_all();                                    // every node fixed where it is
  void release_all();                                 // every node free
  void move_with(int node, const Eigen::Vector3d& velocity);  // clamped: all components prescribed
  bool is_clamped(int node) const { return membrane_.is_prescribed(node, 2); }
  // Eq. 27 loads on the nodes, kept until the next call.
  void set_pressure_forces(std::vector<Eigen::Vector3d> forces) { pressure_ = std::move(forces); }

  // Outward radial force the specimen exerts on the membrane through contact, N.
  double outward_contact_force() const;
  int contact_count() const { return contacts_.stats().contacts; }
  double kinetic_energy() const { return membrane_.kinetic_energy(); }
  double strain_energy() const { return coupled_.membrane_strain_energy(); }
  void check_elements(std::int64_t step) const { membrane_.check_elements(step); }

  FemMembraneCheckpoint checkpoint() const;
  void restore(const FemMembraneCheckpoint& checkpoint);

 private:
  std::vector<Eigen::Vector3d> reference_;
  fem::ExplicitMembrane membrane_;
  coupling::MembraneContacts contacts_;
  coupling::CoupledMembraneSystem coupled_;
  std::vector<Eigen::Vector3d> pressure_;
};

// Mass scaling that keeps the membrane from limiting the step below `dt_target`: its element
// estimate and a node held by three contact springs of `contact_stiffness` (the same bound as
// for the ball membrane), with 5 % margin; >= 1.
double fem_membrane_mass_scaling(const meshes::SurfaceMesh& mesh, const fem::ExplicitMembraneParams& params,
                                 double contact_stiffness, double dt_target);

}  // namespace flexmem::triaxial
