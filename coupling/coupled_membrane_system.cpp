#include "coupling/coupled_membrane_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace flexmem::coupling {

CoupledMembraneSystem::CoupledMembraneSystem(dem::DemSystem& dem, fem::ExplicitMembrane& membrane,
                                             MembraneContacts& contacts)
    : dem_(dem), membrane_(membrane), contacts_(contacts) {
  // The contributor runs after the drift of a step, and also when the DEM re-evaluates forces
  // without stepping (first step, rebuilt lists): then shear springs must not advance.
  // With implicit dashpots the contacts' dashpots join the engine's sweep (membrane_contact_dashpots.cpp).
  dem::ContributorDashpots dashpots{[this]() -> const std::vector<dem::ParticleDashpot>& { return contacts_.dashpots(); },
                                    [this](double h, const std::vector<double>& dv, dem::Particles& p) {
                                      contacts_.correct_dashpots(h, dv, p, membrane_, contact_reactions_);
                                    }};
  registration_ = dem_.add_force_contributor(
      "membrane contacts",
      [this](dem::Particles& p, double) {
        const bool after_drift = dem_.step_count() != steps_before_;
        for (auto& f : membrane_.external_force()) f.setZero();
        contacts_.set_record_dashpots(dem_.config().implicit_dashpots);
        contacts_.apply(p, membrane_, after_drift ? dt_ : 0.0);
        contact_reactions_ = membrane_.external_force();
        if (loads_) loads_(membrane_);
      },
      0, {}, std::move(dashpots));
  // Registered second with the same order: called right after the contacts (their reactions are
  // the nodes' external forces); its own name shows the elements' share of the step time.
  element_registration_ = dem_.add_force_contributor("membrane elements", [this](dem::Particles&, double) {
    strain_energy_ = membrane_.compute_forces();
  });
}

void CoupledMembraneSystem::set_state(const CoupledMembraneState& s) {
  if (s.contact_reactions.size() != membrane_.positions().size() && !s.contact_reactions.empty())
    throw Error("coupled membrane state: " + std::to_string(s.contact_reactions.size()) + " contact reactions for " +
                std::to_string(membrane_.positions().size()) + " nodes");
  started_ = s.started;
  contact_reactions_ = s.contact_reactions;
  strain_energy_ = s.strain_energy;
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
  const double dem = dem_.critical_time_step(), elements = membrane_.critical_time_step();
  const auto& law = contacts_.params().law;
  double dt = std::min({dem, elements, membrane_contact_critical_time_step(dem_.particles(), membrane_, law.normal_stiffness)});
  // Springs in parallel add: 1 / dt^2 = 1 / dt_own^2 + k_contacts / (2 m), with the particles'
  // rotation (I = 0.4 m r^2, arm r: k r^2 / (0.8 I)) where the shear springs act; the DEM's and the
  // elements' own estimates are their smallest, so this stays on the safe side.
  const dem::Particles& p = dem_.particles();
  const auto& count = contacts_.particle_contacts();
  const double per_mass = std::max(law.normal_stiffness / 2.0, law.shear_stiffness / 0.8);
  for (std::size_t i = 0; i < count.size() && i < static_cast<std::size_t>(p.size()); ++i)
    if (count[i] > 0) dt = std::min(dt, 1.0 / std::sqrt(1.0 / (dem * dem) + count[i] * per_mass / p.mass[i]));
  const auto& weight = contacts_.node_contact_weight();
  const auto& m = membrane_.masses();
  const double k_node = std::max(law.normal_stiffness, law.shear_stiffness) / 2.0;
  for (std::size_t k = 0; k < weight.size(); ++k)
    if (weight[k] > 0.0 && m[k] > 0.0) dt = std::min(dt, 1.0 / std::sqrt(1.0 / (elements * elements) + weight[k] * k_node / m[k]));
  return dt;
}

}  // namespace flexmem::coupling
