#include "coupling/coupled_membrane_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexmem::coupling {

CoupledMembraneSystem::CoupledMembraneSystem(dem::DemSystem& dem, fem::ExplicitMembrane& membrane,
                                             MembraneContacts& contacts)
    : dem_(dem), membrane_(membrane), contacts_(contacts) {
  // The hook runs after the drift of a step, and also when the DEM re-evaluates forces
  // without stepping (first step, rebuilt lists): then shear springs must not advance.
  dem_.set_force_hook([this](dem::Particles& p, double) {
    const bool after_drift = dem_.step_count() != steps_before_;
    for (auto& f : membrane_.external_force()) f.setZero();
    contacts_.apply(p, membrane_, after_drift ? dt_ : 0.0);
    if (loads_) loads_(membrane_);
    strain_energy_ = membrane_.compute_forces();
  });
}

void CoupledMembraneSystem::step(double dt) {
  dt_ = dt;
  steps_before_ = dem_.step_count();
  if (!started_) {  // forces of the initial state for both first half kicks
    dem_.compute_forces();
    started_ = true;
  }
  membrane_.begin_step(dt);
  dem_.step(dt);
  membrane_.end_step(dt);
}

double membrane_contact_critical_time_step(const dem::Particles& particles, const fem::ExplicitMembrane& membrane,
                                           double normal_stiffness) {
  double lightest = std::numeric_limits<double>::infinity();
  for (double m : particles.mass) lightest = std::min(lightest, m);
  for (double m : membrane.masses())
    if (m > 0.0) lightest = std::min(lightest, m);
  if (!std::isfinite(lightest) || normal_stiffness <= 0.0) return std::numeric_limits<double>::infinity();
  return std::sqrt(2.0 * lightest / normal_stiffness);
}

double CoupledMembraneSystem::critical_time_step() {
  return std::min({dem_.critical_time_step(), membrane_.critical_time_step(),
                   membrane_contact_critical_time_step(dem_.particles(), membrane_, contacts_.params().law.normal_stiffness)});
}

}  // namespace flexmem::coupling
