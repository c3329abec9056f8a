// The FEM membrane's contact dashpots in the implicit correction (dem/system_dashpots.cpp): the
// engine has swept the particles (their diagonal includes these dashpots); here each node's
// velocity change comes from its own diagonal, dv = h f / (m + h D) per free component (a
// prescribed one keeps its velocity), and every contact adds -C dv, with dv the change of the
// particle's velocity less the contact point's (barycentric weights of the nodes'), to the
// particle and, by the weights, to its triangle's nodes. Serial, in the recorded particle order:
// the same bits on any thread count. The nodes' mass-proportional damping stays out of D.
#include <Eigen/Core>

#include "coupling/membrane_contact.hpp"
#include "dem/dashpot_law.hpp"

namespace flexmem::coupling {

void MembraneContacts::correct_dashpots(double h, const std::vector<double>& particle_dv, dem::Particles& p,
                                        fem::ExplicitMembrane& membrane, std::vector<Eigen::Vector3d>& reactions) {
  const std::size_t nodes = membrane.positions().size();
  node_diag_.assign(nodes, Eigen::Vector3d::Zero());
  node_dv_.assign(nodes, Eigen::Vector3d::Zero());
  // A dashpot c on n . dv adds c n_d^2 to dof d, the shear one c (1 - n_d^2); node k sees w_k^2 of it.
  for (std::size_t q = 0; q < dashpots_.size(); ++q) {
    const dem::ParticleDashpot& d = dashpots_[q];
    const auto& tri = triangles_[dashpot_nodes_[q].triangle];
    for (int k = 0; k < 3; ++k) {
      const double w2 = dashpot_nodes_[q].barycentric[k] * dashpot_nodes_[q].barycentric[k];
      for (int a = 0; a < 3; ++a) {
        const double na2 = d.n[a] * d.n[a];
        node_diag_[tri[k]][a] += w2 * (d.cn * na2 + d.ct * (1.0 - na2));
      }
    }
  }
  const auto& mass = membrane.masses();
  std::vector<Eigen::Vector3d>& force = membrane.force();
  for (std::size_t k = 0; k < nodes; ++k) {
    if (mass[k] <= 0.0 || node_diag_[k].isZero()) continue;
    for (int a = 0; a < 3; ++a)
      if (!membrane.is_prescribed(static_cast<int>(k), a)) node_dv_[k][a] = h * force[k][a] / (mass[k] + h * node_diag_[k][a]);
  }
  for (std::size_t q = 0; q < dashpots_.size(); ++q) {
    const dem::ParticleDashpot& d = dashpots_[q];
    const auto& tri = triangles_[dashpot_nodes_[q].triangle];
    const Eigen::Vector3d& w = dashpot_nodes_[q].barycentric;
    const int i = d.particle;
    const Eigen::Vector3d surface = w[0] * node_dv_[tri[0]] + w[1] * node_dv_[tri[1]] + w[2] * node_dv_[tri[2]];
    double rel[3], spin[3];
    for (int a = 0; a < 3; ++a) {
      rel[a] = particle_dv[6 * i + a] - surface[a];
      spin[a] = p.radius[i] * particle_dv[6 * i + 3 + a];
    }
    double f[3], arm[3], normal;
    dem::dashpot_force(d.n, d.cn, d.ct, rel, spin, f, arm, normal);
    const Eigen::Vector3d on_particle(f[0], f[1], f[2]);
    p.force[i] += on_particle;
    p.torque[i] -= p.radius[i] * Eigen::Vector3d(arm[0], arm[1], arm[2]);
    const std::array<Eigen::Vector3d, 3> on_nodes = node_reactions(w, on_particle);
    for (int k = 0; k < 3; ++k) {
      force[tri[k]] += on_nodes[k];
      reactions[tri[k]] += on_nodes[k];
    }
  }
}

}  // namespace flexmem::coupling
