// Implicit dashpots (DemConfig::implicit_dashpots). Velocity Verlet reads each dashpot at the
// half-step velocity v_{n+1/2}; with many contacts per body the stiffest modes are overdamped
// and that lag limits the stable step to ~0.31 x the undamped estimate (docs/time_step.md).
// Reading the dashpots at the end-of-step velocity instead, (M + h C) dv = h F with h = dt / 2,
// C the damping matrix of every dashpot and F the forces just evaluated, would lift the limit to
// the undamped one. One Jacobi sweep approximates it (0.84 x the estimate on a damped block, 2.7x
// the half-step onset): dv = h (M + h D)^-1 F with D the diagonal of C, and every dashpot then adds
// -C dv to the forces, which the second half kick and the next step's first one use. Sliding and
// frictionless contacts keep their tangential force (their shear dashpot is inside the Coulomb cap,
// not linear). A force contributor's dashpots to bodies outside the engine (the FEM membrane's
// contacts, ContributorDashpots) join the same sweep. The sweeps run in a fixed order on one
// thread, so the result does not depend on the thread count.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/dashpot_law.hpp"
#include "dem/system.hpp"
#include "dem/system_kernels.hpp"

namespace flexmem::dem {

void DemSystem::correct_dashpots(double dt) {
  const int n = p_.size();
  const int P = static_cast<int>(planes_.size());
  std::vector<DashpotLink>& links = dashpot_links_;
  links.clear();
  const Vec3* x = p_.position.data();
  const double* r = p_.radius.data();
  // The damped links as the force passes kept them (record_dashpots_): the bulk rows thread by
  // thread (each thread holds a run of rows), the lattice pairs in entry order, the walls by block.
  for (const std::vector<DashpotLink>& part : bulk_links_) links.insert(links.end(), part.begin(), part.end());
  links.insert(links.end(), lattice_links_.begin(), lattice_links_.end());
  for (const std::vector<DashpotLink>& part : wall_links_) links.insert(links.end(), part.begin(), part.end());
  // Bonds: linear dashpots, no cap.
  for (std::size_t k = 0; k < bonds_.size() && damped_bonds_; ++k) {
    const Bond& b = bonds_[k];
    const BondDashpots& c = bond_dashpots_[k];
    if (b.broken || (c.cn == 0.0 && c.cs == 0.0)) continue;
    const Vec3 nrm = (x[b.i] - x[b.j]).normalized();
    links.push_back({b.i, b.j, -1, {nrm[0], nrm[1], nrm[2]}, c.cn, c.cs});
  }
  // Dashpots to bodies outside the engine: they add to the particles' diagonal here, and their
  // owner applies them once the particles' dv is known.
  std::vector<const ContributorDashpots*>& outside = outside_dashpots_;
  outside.clear();
  if (contributors_) contributors_->dashpots(outside);
  std::size_t outside_links = 0;
  for (const ContributorDashpots* c : outside) outside_links += c->links().size();
  if (links.empty() && outside_links == 0) return;

  // D, the diagonal of C: a dashpot c on n . dv adds c n_d^2 to translation dof d; the shear
  // dashpot on the slip (1 - n n^T) dv - (r w) x n adds c (1 - n_d^2) to it and c r^2 (1 - n_d^2)
  // to rotation dof d. D and dv stay zero outside the linked bodies (reset below).
  const double h = 0.5 * dt;
  dashpot_diag_.resize(6 * static_cast<std::size_t>(n), 0.0);
  dashpot_dv_.resize(6 * static_cast<std::size_t>(n), 0.0);
  dashpot_bodies_.clear();
  double* D = dashpot_diag_.data();
  double* dv = dashpot_dv_.data();
  auto add_diag = [&](int i, const DashpotLink& l) {
    double* Di = D + 6 * i;
    if (Di[0] == 0.0 && Di[1] == 0.0 && Di[2] == 0.0) dashpot_bodies_.push_back(i);  // any link adds to one of them
    const double ri2 = r[i] * r[i];
    for (int d = 0; d < 3; ++d) {
      const double nd2 = l.n[d] * l.n[d], td = l.ct * (1.0 - nd2);
      Di[d] += l.cn * nd2 + td;
      Di[3 + d] += ri2 * td;
    }
  };
  for (const DashpotLink& l : links) {
    add_diag(l.i, l);
    if (l.j >= 0) add_diag(l.j, l);
  }
  for (const ContributorDashpots* c : outside)
    for (const ParticleDashpot& d : c->links())
      add_diag(d.particle, DashpotLink{d.particle, -1, -1, {d.n[0], d.n[1], d.n[2]}, d.cn, d.ct});
  // One Jacobi sweep: dv = h (M + h D)^-1 F per dof; a body with a fixed dof keeps its velocity.
  for (int i : dashpot_bodies_) {
    if (p_.fixity[i] != 0) continue;
    const double hm = h * inv_mass_[i], hi = h * inv_inertia_[i];
    const double load[6] = {p_.force[i][0], p_.force[i][1], p_.force[i][2], p_.torque[i][0], p_.torque[i][1], p_.torque[i][2]};
    const double hw[6] = {hm, hm, hm, hi, hi, hi};
    for (int d = 0; d < 6; ++d) dv[6 * i + d] = hw[d] * load[d] / (1.0 + hw[d] * D[6 * i + d]);
  }
  for (const ContributorDashpots* c : outside) c->correct(h, dashpot_dv_, p_);
  // Every dashpot adds -C dv: its law applied to the velocity change.
  for (const DashpotLink& l : links) {
    const int i = l.i, j = l.j;
    const double ri = r[i], rj = j >= 0 ? r[j] : 0.0;
    double rel[3], spin[3];
    for (int d = 0; d < 3; ++d) {
      rel[d] = dv[6 * i + d] - (j >= 0 ? dv[6 * j + d] : 0.0);
      spin[d] = ri * dv[6 * i + 3 + d] + (j >= 0 ? rj * dv[6 * j + 3 + d] : 0.0);
    }
    double f[3], a[3], normal;
    dashpot_force(l.n, l.cn, l.ct, rel, spin, f, a, normal);
    for (int d = 0; d < 3; ++d) {
      p_.force[i][d] += f[d];
      p_.torque[i][d] -= ri * a[d];
    }
    if (j >= 0) {
      for (int d = 0; d < 3; ++d) {
        p_.force[j][d] -= f[d];
        p_.torque[j][d] -= rj * a[d];
      }
    } else {
      WallLoad& load = l.wall < P ? plane_loads_[l.wall] : cylinder_loads_[l.wall - P];
      for (int d = 0; d < 3; ++d) load.force[d] -= f[d];
      load.normal_force += normal;
    }
  }
  for (int i : dashpot_bodies_)
    for (int d = 0; d < 6; ++d) D[6 * i + d] = dv[6 * i + d] = 0.0;
  refresh_wall_stresses();
}

}  // namespace flexmem::dem
