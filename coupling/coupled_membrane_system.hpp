#pragma once
// One time loop for the DEM particles and the FEM membrane nodes, with the same step:
//   membrane half kick + drift; DEM half kick + drift; forces (the DEM force contributor
//   "membrane contacts" adds the sphere-membrane contacts to both sides, then the membrane
//   loads and its internal forces); with implicit dashpots, the contacts' dashpots corrected in
//   the DEM's sweep (coupling/membrane_contact_dashpots.cpp); DEM and membrane second half kicks.
// The stable step is the smallest of the DEM estimate, the membrane elements' estimate and
// the sphere-membrane contact estimate.
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "coupling/membrane_contact.hpp"
#include "dem/system.hpp"
#include "fem/explicit_membrane.hpp"

namespace flexmem::coupling {

// The coupling's own evolving part, for checkpoints (the DEM, membrane and contacts keep theirs).
struct CoupledMembraneState {
  bool started = false;
  std::vector<Eigen::Vector3d> contact_reactions;  // N per membrane node, of the last force evaluation
  double strain_energy = 0.0;
};

class CoupledMembraneSystem {
 public:
  // Loads on the membrane recomputed every step from its current state (e.g. the Eq. 27
  // follower pressure), added to membrane.external_force().
  using MembraneLoads = std::function<void(fem::ExplicitMembrane& membrane)>;

  // Registers the DEM force contributor "membrane contacts" (removed with this object; a
  // second coupling on the same DemSystem throws); keeps references (all three must outlive
  // this object).
  CoupledMembraneSystem(dem::DemSystem& dem, fem::ExplicitMembrane& membrane, MembraneContacts& contacts);
  CoupledMembraneSystem(const CoupledMembraneSystem&) = delete;
  CoupledMembraneSystem& operator=(const CoupledMembraneSystem&) = delete;

  void set_membrane_loads(MembraneLoads loads) { loads_ = std::move(loads); }
  void step(double dt);

  // min(DEM estimate, membrane elements, sphere-membrane contact springs), s.
  double critical_time_step();
  double membrane_strain_energy() const { return strain_energy_; }
  // Forces the particles exert on each membrane node through contact, last evaluation, N.
  const std::vector<Eigen::Vector3d>& contact_reactions() const { return contact_reactions_; }

  CoupledMembraneState state() const { return {started_, contact_reactions_, strain_energy_}; }
  void set_state(const CoupledMembraneState& s);

 private:
  dem::DemSystem& dem_;
  fem::ExplicitMembrane& membrane_;
  MembraneContacts& contacts_;
  MembraneLoads loads_;
  double dt_ = 0.0;
  double strain_energy_ = 0.0;
  std::vector<Eigen::Vector3d> contact_reactions_;
  std::int64_t steps_before_ = 0;
  bool started_ = false;
  dem::ForceRegistration registration_;  // last two: removed before the state they capture
  dem::ForceRegistration element_registration_;
};

// Stable step of a spring of stiffness k between the lightest particle and the lightest
// membrane node: sqrt(2 m_min / k) as for the DEM estimate's worst dof, s.
double membrane_contact_critical_time_step(const dem::Particles& particles, const fem::ExplicitMembrane& membrane,
                                           double normal_stiffness);

}  // namespace flexmem::coupling
