#include "triaxial/fem_membrane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexmem::triaxial {

TriaxialFemMembrane::TriaxialFemMembrane(dem::DemSystem& dem, const meshes::SurfaceMesh& reference,
                                         const fem::ExplicitMembraneParams& params, const coupling::MembraneContactParams& contact,
                                         double max_particle_radius)
    : reference_(reference.nodes),
      membrane_(reference, params),
      contacts_(reference, contact, max_particle_radius),
      coupled_(dem, membrane_, contacts_),
      pressure_(reference.nodes.size(), Eigen::Vector3d::Zero()) {
  coupled_.set_membrane_loads([this](fem::ExplicitMembrane& m) {
    auto& f = m.external_force();
    for (std::size_t k = 0; k < f.size(); ++k) f[k] += pressure_[k];
  });
}

void TriaxialFemMembrane::hold_all() {
  for (int k = 0; k < node_count(); ++k) membrane_.prescribe_velocity(k, Eigen::Vector3d::Zero());
}

void TriaxialFemMembrane::release_all() {
  for (int k = 0; k < node_count(); ++k) membrane_.release(k);
}

void TriaxialFemMembrane::move_with(int node, const Eigen::Vector3d& velocity) { membrane_.prescribe_velocity(node, velocity); }

double TriaxialFemMembrane::outward_contact_force() const {
  const auto& x = membrane_.positions();
  const auto& f = coupled_.contact_reactions();
  double sum = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Eigen::Vector3d er(x[k].x(), x[k].y(), 0.0);
    const double n = er.norm();
    if (n > 0.0) sum += f[k].dot(er) / n;
  }
  return sum;
}

FemMembraneCheckpoint TriaxialFemMembrane::checkpoint() const {
  return {reference_, membrane_.state(), contacts_.state(), coupled_.state(), pressure_};
}

void TriaxialFemMembrane::restore(const FemMembraneCheckpoint& c) {
  membrane_.set_state(c.membrane);
  contacts_.set_state(c.contacts);
  coupled_.set_state(c.coupled);
  if (c.pressure_forces.size() == pressure_.size()) pressure_ = c.pressure_forces;
}

double fem_membrane_mass_scaling(const meshes::SurfaceMesh& mesh, const fem::ExplicitMembraneParams& params,
                                 double contact_stiffness, double dt_target) {
  fem::ExplicitMembraneParams unit = params;
  unit.mass_scaling = 1.0;
  const fem::ExplicitMembrane probe(mesh, unit);
  const double dt_elements = probe.critical_time_step();
  double lightest = std::numeric_limits<double>::infinity();
  for (double m : probe.masses())
    if (m > 0.0) lightest = std::min(lightest, m);
  double scale = 1.0;
  if (dt_elements < dt_target) scale = std::max(scale, std::pow(dt_target / dt_elements, 2));
  // sqrt(2 m / 3k) >= dt_target  (three springs on the lightest node)
  if (contact_stiffness > 0.0) scale = std::max(scale, dt_target * dt_target * 3.0 * contact_stiffness / (2.0 * lightest));
  return scale > 1.0 ? 1.05 * scale : 1.0;
}

}  // namespace flexmem::triaxial
