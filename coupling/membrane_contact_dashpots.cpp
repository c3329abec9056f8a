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
  // D and dv stay zero outside the nodes this step's dashpots reach (listed, reset at the end).
  node_diag_.resize(nodes, Eigen::Vector3d::Zero());
  node_dv_.resize(nodes, Eigen::Vector3d::Zero());
  node_linked_.resize(nodes, 0);
  linked_nodes_.clear();
  // A dashpot c on n . dv adds c n_d^2 to dof d, the shear one c (1 - n_d^2); node k sees w_k^2 of it.
  for (std::size_t q = 0; q < dashpots_.size(); ++q) {
    const dem::ParticleDashpot& d = dashpots_[q];
    const auto& tri = triangles_[dashpot_nodes_[q].triangle];
    for (int k = 0; k < 3; ++k) {
      if (!node_linked_[tri[k]]) {
        node_linked_[tri[k]] = 1;
        linked_nodes_.push_back(tri[k]);
      }
      const double w2 = dashpot_nodes_[q].barycentric[k] * dashpot_nodes_[q].barycentric[k];
      for (int a = 0; a < 3; ++a) {
        const double na2 = d.n[a] * d.n[a];
        node_diag_[tri[k]][a] += w2 * (d.cn * na2 + d.ct * (1.0 - na2));
      }
    }
  }
  const auto& mass = membrane.masses();
  std::vector<Eigen::Vector3d>& force = membrane.force();
  for (const int k : linked_nodes_) {  // each node on its own: the order does not matter
    if (mass[k] <= 0.0 || node_diag_[k].isZero()) continue;
    for (int a = 0; a < 3; ++a)
      if (!membrane.is_prescribed(k, a)) node_dv_[k][a] = h * force[k][a] / (mass[k] + h * node_diag_[k][a]);
  }
  for (std::size_t q = 0; q < dashpots_.size(); ++q) {
    const dem::ParticleDashpot& d = dashpots_[q];
    const auto& tri = triangles_[dashpot_nodes_[q].triangle];
    const Eigen::Vector3d& w = dashpot_nodes_[q].barycentric;
    const int i = d.particle;
    const double* dv0 = node_dv_[tri[0]].data();
    const double* dv1 = node_dv_[tri[1]].data();
    const double* dv2 = node_dv_[tri[2]].data();
    const double ri = p.radius[i];
    double rel[3], spin[3];
    for (int a = 0; a < 3; ++a) {
      rel[a] = particle_dv[6 * i + a] - (w[0] * dv0[a] + w[1] * dv1[a] + w[2] * dv2[a]);
      spin[a] = ri * particle_dv[6 * i + 3 + a];
    }
    double f[3], arm[3], normal;
    dem::dashpot_force(d.n, d.cn, d.ct, rel, spin, f, arm, normal);
    // Scalar updates (no Eigen temporaries from the scalars: they stall on store forwarding).
    double* fi = p.force[i].data();
    double* ti = p.torque[i].data();
    for (int a = 0; a < 3; ++a) {
      fi[a] += f[a];
      ti[a] -= ri * arm[a];
    }
    for (int k = 0; k < 3; ++k) {  // node k: -w_k f (node_reactions)
      double* fk = force[tri[k]].data();
      double* rk = reactions[tri[k]].data();
      for (int a = 0; a < 3; ++a) {
        const double on_node = -w[k] * f[a];
        fk[a] += on_node;
        rk[a] += on_node;
      }
    }
  }
  for (const int k : linked_nodes_) {
    node_diag_[k].setZero();
    node_dv_[k].setZero();
    node_linked_[k] = 0;
  }
}

}  // namespace flexmem::coupling
