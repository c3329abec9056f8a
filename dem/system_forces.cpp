// DemSystem force evaluation: pair contact rows, wall contacts, gravity and external loads,
// bonds, force contributors, and the deterministic reductions of it all.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include "dem/system_kernels.hpp"

namespace flexmem::dem {

// Pair contacts of one block of rows: touching pairs are collected into SoA batches,
// evaluated by the vectorized law, then scattered in ascending pair order (a partner owned by
// another thread, at or beyond owned_end, goes to `ghosts` instead; a contribution to a particle
// that also receives ghosts goes to `own_late`, so that it is summed after them, as one thread would).
template <bool Track>
void DemSystem::pair_rows(int b, double dt, bool update, int owned_end, std::vector<Ghost>& ghosts,
                          std::vector<Ghost>& own_late, Sums& s, LinearContactBatch& B, std::vector<DashpotLink>* links) {
  const int n = p_.size();
  const int i_end = std::min(n, (b + 1) * kBlock);
  const Vec3* __restrict x = p_.position.data();
  const Vec3* __restrict v = p_.velocity.data();
  const Vec3* __restrict w = p_.angular_velocity.data();
  const double* __restrict r = p_.radius.data();
  Vec3* __restrict f = p_.force.data();
  Vec3* __restrict t = p_.torque.data();
  const int* __restrict row = list_.row_start.data();
  const int* __restrict partner = list_.partner.data();
  const LinearContactCoeffs* __restrict coeffs = coeffs_.data();
  Vec3* __restrict shear = shear_.data();
  const int n_pairs = list_.pairs();
  const unsigned char* __restrict deferred = deferred_.empty() ? nullptr : deferred_.data();
  auto flush = [&] {
    linear_contact_batch(B, dt, update, Track);
    if (links)
      for (int k = 0; k < B.size; ++k)
        if (B.cn[k] != 0.0 || B.ct[k] != 0.0)
          links->push_back({B.i[k], B.j[k], -1, {B.nx[k], B.ny[k], B.nz[k]}, B.cn[k], B.slid[k] != 0.0 ? 0.0 : B.ct[k]});
    for (int k = 0; k < B.size; ++k) {
      const int q = B.pair[k];
      shear[q] = Vec3(B.sx[k], B.sy[k], B.sz[k]);
      if constexpr (Track) {
        s.viscous += B.dvisc[k];
        s.friction += B.dfric[k];
      }
      const int i = B.i[k], j = B.j[k];
      if (deferred && deferred[i]) {  // summed after the barrier, behind the earlier threads' ghosts
        own_late.push_back({i, {-B.fx[k], -B.fy[k], -B.fz[k]}, {B.ax[k], B.ay[k], B.az[k]}});
      } else {
        double* fi = f[i].data();
        double* ti = t[i].data();
        const double ri = r[i];
        fi[0] += B.fx[k];
        fi[1] += B.fy[k];
        fi[2] += B.fz[k];
        ti[0] -= ri * B.ax[k];
        ti[1] -= ri * B.ay[k];
        ti[2] -= ri * B.az[k];
      }
      if (j >= owned_end) {  // j belongs to another thread: added after the barrier, in this order
        ghosts.push_back({j, {B.fx[k], B.fy[k], B.fz[k]}, {B.ax[k], B.ay[k], B.az[k]}});
      } else if (deferred && deferred[j]) {
        own_late.push_back({j, {B.fx[k], B.fy[k], B.fz[k]}, {B.ax[k], B.ay[k], B.az[k]}});
      } else {
        double* fj = f[j].data();
        double* tj = t[j].data();
        const double rj = r[j];
        fj[0] -= B.fx[k];
        fj[1] -= B.fy[k];
        fj[2] -= B.fz[k];
        tj[0] -= rj * B.ax[k];
        tj[1] -= rj * B.ay[k];
        tj[2] -= rj * B.az[k];
      }
    }
    B.size = 0;
    B.shear_damping = false;
  };
  B.size = 0;
  B.shear_damping = false;
  for (int i = b * kBlock; i < i_end; ++i) {
    const int q_end = row[i + 1];
    int q = row[i];
    if (q == q_end) continue;
    const double xi0 = x[i][0], xi1 = x[i][1], xi2 = x[i][2];
    const double vi0 = v[i][0], vi1 = v[i][1], vi2 = v[i][2];
    const double ri = r[i];
    const double sw0 = ri * w[i][0], sw1 = ri * w[i][1], sw2 = ri * w[i][2];
    for (; q < q_end; ++q) {
      const int j = partner[q];
      if (q + 16 < n_pairs) {  // partners far ahead in memory: fetch them early
        const int jf = partner[q + 16];
        __builtin_prefetch(x[jf].data());
        __builtin_prefetch(v[jf].data());
        __builtin_prefetch(w[jf].data());
      }
      const double* xj = x[j].data();
      const double dx = xi0 - xj[0], dy = xi1 - xj[1], dz = xi2 - xj[2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double rj = r[j];
      const double radsum = ri + rj;
      if (rsq >= radsum * radsum) {
        if (update) shear[q].setZero();  // history ends with the contact
        continue;
      }
      const double* vj = v[j].data();
      const double* wj = w[j].data();
      if (B.append(q, i, j, dx, dy, dz, rsq, radsum, vi0 - vj[0], vi1 - vj[1], vi2 - vj[2], sw0 + rj * wj[0],
                   sw1 + rj * wj[1], sw2 + rj * wj[2], coeffs[q], shear[q]))
        flush();
    }
  }
  if (B.size > 0) flush();
}

// One wall contact of particle i (normal nrm from the wall to the particle, gap dist < r_i).
template <bool Track>
[[gnu::always_inline]] inline void DemSystem::wall_contact(int i, int wall, int mat, const Vec3& nrm, double dist,
                                                           const Vec3& vw, double dt, bool update,
                                                           Vec3& sh, double* f, double* t,
                                                           WallLoad& load, Sums& s, std::vector<DashpotLink>* links) {
  const double ri = p_.radius[i];
  const LinearContactParams& cp = table_[mat * table_size_ + p_.material[i]];
  const double m = p_.mass[i];  // wall: infinite mass, meff = m
  const LinearContactCoeffs co{cp.normal_stiffness, cp.shear_stiffness, cp.friction,
                               normal_damping_coefficient(cp, m), shear_damping_coefficient(cp, m)};
  const Vec3& v = p_.velocity[i];
  const Vec3& w = p_.angular_velocity[i];
  const Vec3 dv(v[0] - vw[0], v[1] - vw[1], v[2] - vw[2]);
  const Vec3 spin(ri * w[0], ri * w[1], ri * w[2]);
  const LinearContactForce c = linear_contact(co, nrm, ri - dist, dv, spin, dt, update, sh);
  if (links && (co.cn != 0.0 || co.ct != 0.0))
    links->push_back({i, -1, wall, {nrm[0], nrm[1], nrm[2]}, co.cn, c.slid != 0.0 ? 0.0 : co.ct});
  for (int d = 0; d < 3; ++d) {
    f[d] += c.force[d];
    t[d] -= ri * c.torque_arm[d];
    load.force[d] -= c.force[d];
  }
  load.normal_force += c.normal_force;
  load.stiffness += co.kn;
  load.damping += co.cn;
  ++load.contacts;
  if constexpr (Track) {
    s.viscous += c.dissipated_viscous;
    s.friction += c.dissipated_friction;
    s.walls += (c.force[0] * vw[0] + c.force[1] * vw[1] + c.force[2] * vw[2]) * dt;
  }
}

// Walls, gravity and external load of particle i; wall loads go to this block's slots.
template <bool Track>
[[gnu::always_inline]] inline void DemSystem::particle_loads(int i, double dt, bool update, WallLoad* loads, Sums& s,
                                                             std::vector<DashpotLink>* links) {
  double* fp = p_.force[i].data();
  double* tp = p_.torque[i].data();
  double f[3] = {fp[0], fp[1], fp[2]};
  double t[3] = {tp[0], tp[1], tp[2]};
  const double* xp = p_.position[i].data();
  const double x0 = xp[0], x1 = xp[1], x2 = xp[2];
  const double ri = p_.radius[i];
  const int P = static_cast<int>(planes_.size());
  std::uint32_t touch = wall_touch_[i];
  // Only walls that were within r + skin at the last build can touch (Verlet idea for walls).
  const PlaneGeom* pg = plane_geom_.data();
  for (std::uint32_t todo = wall_candidates_[i] | touch; todo; todo &= todo - 1) {
    const int k = std::countr_zero(todo);
    const std::uint32_t bit = 1u << k;
    if (k < P) {
      const double gap = x0 * pg[k].n[0] + x1 * pg[k].n[1] + x2 * pg[k].n[2] - pg[k].offset;
      if (gap < ri) {
        const PlaneWall& pw = planes_[k];
        touch |= bit;
        wall_contact<Track>(i, k, pw.material, pw.normal, gap, pw.velocity, dt, update, wall_shear_[k][i], f, t,
                            loads[k], s, links);
        continue;
      }
    } else {
      const CylinderWall& cw = cylinders_[k - P];
      const Vec3 rel(x0 - cw.axis_point[0], x1 - cw.axis_point[1], x2 - cw.axis_point[2]);
      const Vec3 rad = rel - rel.dot(cw.axis) * cw.axis;
      const double rho = rad.norm();
      const double gap = cw.radius - rho;
      if (gap < ri && rho > 0.0 && cw.enabled) {
        touch |= bit;
        const Vec3 nrm = -rad / rho;                // from the wall towards the axis
        const Vec3 vw = -cw.radial_velocity * nrm;  // dR/dt moves the surface along e_r
        wall_contact<Track>(i, k, cw.material, nrm, gap, vw, dt, update, wall_shear_[k][i], f, t, loads[k], s, links);
        continue;
      }
    }
    if (touch & bit) {
      if (update) wall_shear_[k][i].setZero();  // history ends with the contact
      touch &= ~bit;
    }
  }
  if (update) wall_touch_[i] = touch;
  const double gm = gravity_mass_[i];  // gravity acts on the true (unscaled) mass
  const double* fe = p_.external_force[i].data();
  const double* te = p_.external_torque[i].data();
  const double* g = config_.gravity.data();
  for (int d = 0; d < 3; ++d) {
    fp[d] = f[d] + gm * g[d] + fe[d];
    tp[d] = t[d] + te[d];
  }
}


template <bool Track>
void DemSystem::evaluate(double dt, bool update, bool zeroed, bool fuse_kick, PhaseClock* clock) {
  const int n = p_.size();
  const int nb = block_count(n);
  const int nt = working_threads();
  const int W = static_cast<int>(planes_.size() + cylinders_.size());
  sums_.assign(nb, Sums{});
  if (static_cast<int>(batch_.size()) < nt) batch_.resize(nt);
  plane_geom_.resize(planes_.size());
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    const PlaneWall& pw = planes_[k];
    plane_geom_[k] = {{pw.normal[0], pw.normal[1], pw.normal[2]},
                      pw.enabled ? pw.normal.dot(pw.point) : -std::numeric_limits<double>::infinity()};
  }
  wall_partial_.assign(static_cast<std::size_t>(nb) * W, WallLoad{});
  if (!zeroed) {
    std::fill(p_.force.begin(), p_.force.end(), Vec3::Zero());
    std::fill(p_.torque.begin(), p_.torque.end(), Vec3::Zero());
  }
  // Each thread owns a contiguous range of blocks and scatters pair forces into its own
  // particles; a contribution to another thread's particle is kept as a ghost and added by
  // the owner after the barrier, in thread then pair order. A particle that receives ghosts
  // (marked by mark_deferred) gets its own thread's contributions after them: every particle
  // sums its pair forces in ascending pair order, as on one thread, so the result does not
  // depend on the thread count, bitwise.
  if (static_cast<int>(ghosts_.size()) < nt) ghosts_.resize(nt);
  if (static_cast<int>(late_.size()) < nt) late_.resize(nt);
  mark_deferred(nt);
  if (record_dashpots_) {
    if (static_cast<int>(bulk_links_.size()) < nt) bulk_links_.resize(nt);
    for (auto& l : bulk_links_) l.clear();
    lattice_links_.clear();
    wall_links_.resize(nb);
    for (auto& l : wall_links_) l.clear();
  }
  auto owned = [&](int t, int& b0, int& b1) {
    b0 = static_cast<int>(static_cast<long long>(nb) * t / nt);
    b1 = static_cast<int>(static_cast<long long>(nb) * (t + 1) / nt);
  };
#pragma omp parallel num_threads(nt) if (nt > 1)
  {
    const int t = nt > 1 ? omp_get_thread_num() : 0;
    int b0 = 0, b1 = 0;
    owned(t, b0, b1);
    const int lo = std::min(n, b0 * kBlock), hi = std::min(n, b1 * kBlock);
    ghosts_[t].clear();
    late_[t].clear();
    std::vector<DashpotLink>* links = record_dashpots_ ? &bulk_links_[t] : nullptr;
    for (int b = b0; b < b1; ++b) pair_rows<Track>(b, dt, update, hi, ghosts_[t], late_[t], sums_[b], batch_[t], links);
#pragma omp barrier
    auto add = [&](const Ghost& g) {
      const double rj = p_.radius[g.j];
      double* fj = p_.force[g.j].data();
      double* tj = p_.torque[g.j].data();
      for (int d = 0; d < 3; ++d) {
        fj[d] -= g.f[d];
        tj[d] -= rj * g.a[d];
      }
    };
    for (int u = 0; u < t; ++u)
      for (const Ghost& g : ghosts_[u])
        if (g.j >= lo && g.j < hi) add(g);
    for (const Ghost& g : late_[t]) add(g);
  }
  if (clock) clock->lap(timing_.pairs);
  // The lattice pairs after the bulk ones, before the walls: with the lattice bodies last in id
  // order (the membrane balls), every body sums its pairs in ascending (i, j) order, as one list would.
  if (lattice_.rows.pairs() > 0) lattice_contacts<Track>(dt, update);
  if (clock) clock->lap(timing_.lattice_pairs);
#pragma omp parallel num_threads(nt) if (nt > 1)
  {
    const int t = nt > 1 ? omp_get_thread_num() : 0;
    int b0 = 0, b1 = 0;
    owned(t, b0, b1);
    for (int b = b0; b < b1; ++b) {
      const int i_end = std::min(n, (b + 1) * kBlock);
      for (int i = b * kBlock; i < i_end; ++i) {
        particle_loads<Track>(i, dt, update, wall_partial_.data() + static_cast<std::size_t>(b) * W, sums_[b],
                              record_dashpots_ ? &wall_links_[b] : nullptr);
        if (fuse_kick) finish_particle<Track>(i, dt, sums_[b]);
      }
    }
  }
  if (clock) clock->lap(timing_.walls_and_loads);
  if (!bonds_.empty()) bond_forces(dt, update);
  if (clock) clock->lap(timing_.bonds);
  if (has_contributors()) {
    contributors_->call(p_, time_, clock != nullptr);  // each contributor timed there
    double untimed = 0.0;
    if (clock) clock->lap(untimed);
  }
  // Wall loads: block partial sums in block order.
  for (int k = 0; k < W; ++k) {
    WallLoad L;
    for (int b = 0; b < nb; ++b) {
      const WallLoad& q = wall_partial_[static_cast<std::size_t>(b) * W + k];
      L.force += q.force;
      L.normal_force += q.normal_force;
      L.stiffness += q.stiffness;
      L.damping += q.damping;
      L.contacts += q.contacts;
    }
    const int P = static_cast<int>(planes_.size());
    (k < P ? plane_loads_[k] : cylinder_loads_[k - P]) = L;
  }
  refresh_wall_stresses();
  if (clock) clock->lap(timing_.walls_and_loads);
}

void DemSystem::refresh_wall_stresses() {
  for (std::size_t k = 0; k < planes_.size(); ++k) plane_loads_[k].stress = plane_loads_[k].normal_force / planes_[k].area;
  for (std::size_t k = 0; k < cylinders_.size(); ++k) {
    const CylinderWall& c = cylinders_[k];
    cylinder_loads_[k].stress = cylinder_loads_[k].normal_force / (2.0 * std::numbers::pi * c.radius * c.height);
  }
}

// Particles owned by one thread that are partners of rows owned by an earlier thread (they
// receive ghosts), for the split of nt threads; none on one thread. Redone after each build.
void DemSystem::mark_deferred(int nt) {
  if (nt == deferred_threads_ && deferred_builds_ == builds_) return;
  deferred_threads_ = nt;
  deferred_builds_ = builds_;
  deferred_.clear();
  if (nt <= 1) return;
  const int n = p_.size();
  const int nb = block_count(n);
  deferred_.assign(n, 0);
  for (int t = 1; t < nt; ++t) {
    const int lo = std::min(n, static_cast<int>(static_cast<long long>(nb) * t / nt) * kBlock);
    const int hi = std::min(n, static_cast<int>(static_cast<long long>(nb) * (t + 1) / nt) * kBlock);
    for (int q = 0; q < list_.row_start[lo]; ++q)
      if (list_.partner[q] >= lo && list_.partner[q] < hi) deferred_[list_.partner[q]] = 1;
  }
}

// Per bond its dashpot constants (they need the masses, fixed while the neighbour list lives)
// and per particle its bonds, ascending: built with the list.
void DemSystem::build_bond_stream() {
  const int nbnd = static_cast<int>(bonds_.size());
  const int n = p_.size();
  bond_dashpots_.resize(nbnd);
  damped_bonds_ = false;
  for (int k = 0; k < nbnd; ++k) {
    const Bond& b = bonds_[k];
    const BondParams& bp = bond_params_[b.params];
    const double meff = effective_mass(p_.mass[b.i], p_.mass[b.j]);
    bond_dashpots_[k] = {2.0 * bp.normal_damping_ratio * std::sqrt(meff * bp.normal_stiffness),
                         2.0 * bp.shear_damping_ratio * std::sqrt(meff * bp.shear_stiffness)};
    damped_bonds_ = damped_bonds_ || bond_dashpots_[k].cn != 0.0 || bond_dashpots_[k].cs != 0.0;
  }
  bond_row_.assign(n + 1, 0);
  for (const Bond& b : bonds_) {
    ++bond_row_[b.i + 1];
    ++bond_row_[b.j + 1];
  }
  for (int i = 0; i < n; ++i) bond_row_[i + 1] += bond_row_[i];
  bond_entry_.resize(bond_row_[n]);
  std::vector<int> fill(bond_row_.begin(), bond_row_.end() - 1);
  for (int k = 0; k < nbnd; ++k) {  // ascending bond order in every row
    bond_entry_[fill[bonds_[k].i]++] = k;
    bond_entry_[fill[bonds_[k].j]++] = ~k;  // j side: the reaction
  }
  bonded_.clear();
  for (int i = 0; i < n; ++i)
    if (bond_row_[i + 1] > bond_row_[i]) bonded_.push_back(i);
}

// The fixed-topology bonds, streamed: each bond's force from its two particles (no search), in
// chunks of one vectorized batch (the law of contact_bond.hpp, same rounding). A bond's result
// does not depend on its chunk; every particle sums its bonds in bond order, as a serial scatter
// would, so the result does not depend on the thread count either.
void DemSystem::bond_forces(double dt, bool update) {
  const int nbnd = static_cast<int>(bonds_.size());
  const bool track = config_.track_energy;
  const int nt = nbnd > 4096 ? working_threads() : 1;
  const int chunks = (nbnd + BondBatch::capacity - 1) / BondBatch::capacity;
  // Unbreakable bonds (every strength infinite, as the membrane's) skip the strength checks.
  const bool breakable = std::any_of(bond_params_.begin(), bond_params_.end(), [](const BondParams& bp) {
    return bp.normal_strength < std::numeric_limits<double>::infinity() ||
           bp.shear_strength < std::numeric_limits<double>::infinity();
  });
  auto evaluate_chunk = [&](int q, BondBatch& batch) {
    const int k_end = std::min(nbnd, (q + 1) * BondBatch::capacity);
    batch.size = 0;
    for (int k = q * BondBatch::capacity; k < k_end; ++k) {
      const Bond& b = bonds_[k];
      if (b.broken) continue;
      const BondParams& bp = bond_params_[b.params];
      const double* xi = p_.position[b.i].data();
      const double* xj = p_.position[b.j].data();
      const double* vi = p_.velocity[b.i].data();
      const double* vj = p_.velocity[b.j].data();
      const double* wi = p_.angular_velocity[b.i].data();
      const double* wj = p_.angular_velocity[b.j].data();
      const double ri = p_.radius[b.i], rj = p_.radius[b.j];
      const int m = batch.size++;
      batch.bond[m] = k;
      batch.i[m] = b.i;
      batch.j[m] = b.j;
      batch.ri[m] = ri;
      batch.rj[m] = rj;
      batch.dx[m] = xi[0] - xj[0];
      batch.dy[m] = xi[1] - xj[1];
      batch.dz[m] = xi[2] - xj[2];
      batch.dvx[m] = vi[0] - vj[0];
      batch.dvy[m] = vi[1] - vj[1];
      batch.dvz[m] = vi[2] - vj[2];
      batch.spx[m] = ri * wi[0] + rj * wj[0];
      batch.spy[m] = ri * wi[1] + rj * wj[1];
      batch.spz[m] = ri * wi[2] + rj * wj[2];
      batch.rest[m] = b.rest_length;
      batch.kn[m] = bp.normal_stiffness;
      batch.ks[m] = bp.shear_stiffness;
      batch.cn[m] = bond_dashpots_[k].cn;
      batch.cs[m] = bond_dashpots_[k].cs;
      batch.sx[m] = b.shear.x();
      batch.sy[m] = b.shear.y();
      batch.sz[m] = b.shear.z();
    }
    bond_batch(batch, dt, update, track);
  };
  // Lane m of a batch: stores the shear displacement back, returns whether the bond breaks now.
  auto finish_lane = [&](const BondBatch& batch, int m) {
    Bond& b = bonds_[batch.bond[m]];
    if (update) b.shear = Vec3(batch.sx[m], batch.sy[m], batch.sz[m]);
    if (!breakable) return false;
    const BondParams& bp = bond_params_[b.params];
    bool breaks = batch.tension[m] > bp.normal_strength;
    if (bp.shear_strength < std::numeric_limits<double>::infinity()) {
      const double fsx = batch.fsx[m], fsy = batch.fsy[m], fsz = batch.fsz[m];
      breaks = breaks || std::sqrt(fsx * fsx + fsy * fsy + fsz * fsz) > bp.shear_strength;
    }
    return breaks;
  };
  bool any_broken = false;
  if (nt == 1) {
    // One thread: each bond's force goes straight to its two particles, in bond order, the order
    // in which the gather below sums them: the same sums without the scratch arrays.
    BondBatch batch;
    for (int q = 0; q < chunks; ++q) {
      evaluate_chunk(q, batch);
      for (int m = 0; m < batch.size; ++m) {
        const int k = batch.bond[m];
        if (finish_lane(batch, m)) {  // breaking now: carries nothing
          if (update) {
            bonds_[k].broken = true;
            any_broken = true;
          }
          continue;
        }
        if (track && update) acc_.dissipated_viscous += batch.dissipated[m];
        double* fi = p_.force[batch.i[m]].data();
        double* fj = p_.force[batch.j[m]].data();
        double* ti = p_.torque[batch.i[m]].data();
        double* tj = p_.torque[batch.j[m]].data();
        const double ri = batch.ri[m], rj = batch.rj[m];
        const double f[3] = {batch.fx[m], batch.fy[m], batch.fz[m]};
        const double a[3] = {batch.ax[m], batch.ay[m], batch.az[m]};
        for (int d = 0; d < 3; ++d) {
          fi[d] += f[d];
          ti[d] -= ri * a[d];
          fj[d] -= f[d];
          tj[d] -= rj * a[d];
        }
      }
    }
  } else {
    // Threads: the forces into scratch arrays, then every bonded particle gathers its bonds.
    bond_force_.resize(nbnd);
    bond_arm_.resize(nbnd);
    bond_diss_.resize(nbnd);
    bond_state_.resize(nbnd);
    const int nbonded = static_cast<int>(bonded_.size());
#pragma omp parallel num_threads(nt)
    {
      BondBatch batch;
#pragma omp for schedule(static)
      for (int q = 0; q < chunks; ++q) {
        const int k_end = std::min(nbnd, (q + 1) * BondBatch::capacity);
        for (int k = q * BondBatch::capacity; k < k_end; ++k) bond_state_[k] = 0;  // broken before
        evaluate_chunk(q, batch);
        for (int m = 0; m < batch.size; ++m) {
          const int k = batch.bond[m];
          bond_force_[k] = Vec3(batch.fx[m], batch.fy[m], batch.fz[m]);
          bond_arm_[k] = Vec3(batch.ax[m], batch.ay[m], batch.az[m]);
          if (track) bond_diss_[k] = batch.dissipated[m];
          bond_state_[k] = finish_lane(batch, m) ? 2 : 1;
        }
      }
#pragma omp for schedule(static)
      for (int m = 0; m < nbonded; ++m) {
        const int i = bonded_[m];
        double* f = p_.force[i].data();
        double* t = p_.torque[i].data();
        const double r = p_.radius[i];
        for (int e = bond_row_[i]; e < bond_row_[i + 1]; ++e) {
          const int code = bond_entry_[e];
          const int k = code >= 0 ? code : ~code;
          if (bond_state_[k] != 1) continue;  // broken before, or breaking now: carries nothing
          const double* bf = bond_force_[k].data();
          const double* ba = bond_arm_[k].data();
          if (code >= 0) {
            for (int d = 0; d < 3; ++d) f[d] += bf[d];
          } else {
            for (int d = 0; d < 3; ++d) f[d] -= bf[d];
          }
          for (int d = 0; d < 3; ++d) t[d] -= r * ba[d];
        }
      }
    }
    for (int k = 0; k < nbnd; ++k) {  // in bond order: deterministic
      if (bond_state_[k] == 2 && update) {
        bonds_[k].broken = true;
        any_broken = true;
      }
      if (track && update && bond_state_[k] == 1) acc_.dissipated_viscous += bond_diss_[k];
    }
  }
  if (any_broken) {
    rebuild_exclusions();
    list_valid_ = false;  // broken pairs may now touch
  }
}

void DemSystem::accumulate(const std::vector<Sums>& sums) {
  for (const Sums& s : sums) {
    acc_.dissipated_viscous += s.viscous;
    acc_.dissipated_friction += s.friction;
    acc_.dissipated_local += s.local;
    acc_.work_gravity += s.gravity;
    acc_.work_external += s.external;
    acc_.work_walls += s.walls;
  }
}

void DemSystem::compute_forces() {
  if (!list_valid_) build_list_from(p_.position);
  if (config_.track_energy)
    evaluate<true>(0.0, false, false, false);
  else
    evaluate<false>(0.0, false, false, false);
  forces_current_ = true;
}

// Used by compute_forces here and by step (system_step.cpp).
template void DemSystem::evaluate<true>(double, bool, bool, bool, PhaseClock*);
template void DemSystem::evaluate<false>(double, bool, bool, bool, PhaseClock*);

}  // namespace flexmem::dem
