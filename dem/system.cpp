#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "core/validate_value.hpp"

namespace flexmem::dem {
namespace {

constexpr int kBlock = 512;  // fixed reduction blocks: sums do not depend on the thread count
int block_count(int n) { return (n + kBlock - 1) / kBlock; }

std::string pair_name(int a, int b) {
  return "contact (material " + std::to_string(a) + ", material " + std::to_string(b) + ")";
}

// Second or first half of the velocity update; fixed dofs take their prescribed velocity.
// hm = h / m, hi = h / I (precomputed: no division in the sweep).
[[gnu::always_inline]] inline void kick(Particles& p, int i, double hm, double hi,
                                        const Vec3& axis_point, const Vec3& axis) {
  const std::uint8_t fx = p.fixity[i];
  double* v = p.velocity[i].data();
  double* w = p.angular_velocity[i].data();
  const double* f = p.force[i].data();
  const double* t = p.torque[i].data();
  if (fx == 0) {
    for (int d = 0; d < 3; ++d) {
      v[d] += hm * f[d];
      w[d] += hi * t[d];
    }
    return;
  }
  for (int d = 0; d < 3; ++d) {
    v[d] = (fx & (fix_x << d)) ? p.prescribed_velocity[i][d] : v[d] + hm * f[d];
    w[d] = (fx & (fix_rx << d)) ? p.prescribed_angular_velocity[i][d] : w[d] + hi * t[d];
  }
  if (fx & fix_radial) {
    const Vec3 rel = p.position[i] - axis_point;
    Vec3 er = rel - rel.dot(axis) * axis;
    const double rho = er.norm();
    if (rho > 0.0) {
      er /= rho;
      Eigen::Map<Vec3> vv(v);
      vv += (p.prescribed_velocity[i].dot(er) - vv.dot(er)) * er;
    }
  }
}

}  // namespace

// ---------------------------------------------------------------- set-up

DemSystem::DemSystem(const DemConfig& c) : config_(c) {
  if (config_.threads < 0) reject("DemConfig", "threads", config_.threads, "", ">= 0 (0: OpenMP default)");
  if (!config_.gravity.allFinite()) throw Error("DemConfig: gravity must be finite");
  if (std::isnan(config_.skin) || std::isinf(config_.skin))
    reject("DemConfig", "skin", config_.skin, "m", "finite (< 0: automatic)");
  if (!config_.radial_axis.allFinite() || std::abs(config_.radial_axis.norm() - 1.0) > 1e-12)
    throw Error("DemConfig: radial_axis must be a unit vector");
}

DemSystem::DemSystem(const DemState& s) : DemSystem(s.config) { put_state(s); }

int DemSystem::threads() const {
  return config_.threads > 0 ? config_.threads : std::max(1, omp_get_max_threads());
}

// Small systems run serially: forking threads costs more than it saves. Results do not
// depend on the thread count, so this changes nothing but speed.
int DemSystem::working_threads() const {
  return p_.size() < 4 * kBlock ? 1 : threads();
}

int DemSystem::add_material(const Material& m) {
  validate(m, "material " + std::to_string(materials_.size()));
  materials_.push_back(m);
  const int n = static_cast<int>(materials_.size());
  std::vector<LinearContactParams> t(n * n);
  std::vector<unsigned char> set(n * n, 0);
  for (int a = 0; a < table_size_; ++a)
    for (int b = 0; b < table_size_; ++b) {
      t[a * n + b] = table_[a * table_size_ + b];
      set[a * n + b] = table_set_[a * table_size_ + b];
    }
  table_ = std::move(t);
  table_set_ = std::move(set);
  table_size_ = n;
  return n - 1;
}

void DemSystem::set_contact(int a, int b, const LinearContactParams& p) {
  if (a < 0 || b < 0 || a >= table_size_ || b >= table_size_)
    throw Error("set_contact: material ids " + std::to_string(a) + ", " + std::to_string(b) +
                " must be in [0, " + std::to_string(table_size_) + ")");
  validate(p, pair_name(a, b));
  table_[a * table_size_ + b] = table_[b * table_size_ + a] = p;
  table_set_[a * table_size_ + b] = table_set_[b * table_size_ + a] = 1;
  list_valid_ = false;
}

void DemSystem::set_no_contact(int a, int b) {
  if (a < 0 || b < 0 || a >= table_size_ || b >= table_size_)
    throw Error("set_no_contact: material ids " + std::to_string(a) + ", " + std::to_string(b) +
                " must be in [0, " + std::to_string(table_size_) + ")");
  table_[a * table_size_ + b] = table_[b * table_size_ + a] = LinearContactParams{};
  table_set_[a * table_size_ + b] = table_set_[b * table_size_ + a] = no_contact;
  list_valid_ = false;
}

const LinearContactParams& DemSystem::contact_params(int a, int b) const {
  if (!table_set_[a * table_size_ + b])
    throw Error("no contact parameters for " + pair_name(a, b) + ": call set_contact");
  return table_[a * table_size_ + b];
}

int DemSystem::add_particle(const Vec3& x, double radius, int mat, const Vec3& v, const Vec3& w) {
  const std::string what = "particle " + std::to_string(p_.size());
  require_positive(what, "radius", radius, "m");
  if (mat < 0 || mat >= static_cast<int>(materials_.size()))
    throw Error(what + ": material " + std::to_string(mat) + " does not exist (add_material first)");
  if (!x.allFinite() || !v.allFinite() || !w.allFinite())
    throw Error(what + ": position and velocities must be finite");
  const Material& m = materials_[mat];
  const double mass = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * m.density * m.density_scale;
  require_positive(what, "mass", mass, "kg");
  list_valid_ = false;
  for (auto& ws : wall_shear_) ws.push_back(Vec3::Zero());
  wall_touch_.push_back(0);
  return p_.push_back(x, v, w, radius, mass, 0.4 * mass * radius * radius, mat);
}

int DemSystem::add_bond_params(const BondParams& bp) {
  validate(bp, "bond params " + std::to_string(bond_params_.size()));
  bond_params_.push_back(bp);
  return static_cast<int>(bond_params_.size()) - 1;
}

void DemSystem::rebuild_exclusions() {
  const int n = p_.size();
  exclusions_ = PairExclusions{};
  if (bonds_.empty()) return;
  exclusions_.row_start.assign(n + 1, 0);
  for (const Bond& b : bonds_)
    if (!b.broken) {
      ++exclusions_.row_start[b.i + 1];
      ++exclusions_.row_start[b.j + 1];
    }
  for (int i = 0; i < n; ++i) exclusions_.row_start[i + 1] += exclusions_.row_start[i];
  exclusions_.partner.resize(exclusions_.row_start[n]);
  std::vector<int> fill(exclusions_.row_start.begin(), exclusions_.row_start.end() - 1);
  for (const Bond& b : bonds_)
    if (!b.broken) {
      exclusions_.partner[fill[b.i]++] = b.j;
      exclusions_.partner[fill[b.j]++] = b.i;
    }
  for (int i = 0; i < n; ++i)
    std::sort(exclusions_.partner.begin() + exclusions_.row_start[i],
              exclusions_.partner.begin() + exclusions_.row_start[i + 1]);
}

void DemSystem::add_bonds(std::span<const std::array<int, 2>> edges, int params) {
  if (params < 0 || params >= static_cast<int>(bond_params_.size()))
    throw Error("add_bonds: bond params " + std::to_string(params) + " does not exist");
  for (const auto& e : edges) {
    if (e[0] < 0 || e[1] < 0 || e[0] >= p_.size() || e[1] >= p_.size() || e[0] == e[1])
      throw Error("add_bonds: edge (" + std::to_string(e[0]) + ", " + std::to_string(e[1]) +
                  ") must join two different existing particles");
    Bond b;
    b.i = std::min(e[0], e[1]);
    b.j = std::max(e[0], e[1]);
    b.params = params;
    b.rest_length = (p_.position[b.i] - p_.position[b.j]).norm();
    require_positive("bond (" + std::to_string(b.i) + ", " + std::to_string(b.j) + ")",
                     "rest_length", b.rest_length, "m");
    bonds_.push_back(b);
  }
  rebuild_exclusions();
  list_valid_ = false;
}

int DemSystem::add_plane_wall(const PlaneWall& w) {
  if (planes_.size() + cylinders_.size() >= 32) throw Error("add_plane_wall: at most 32 walls");
  validate(w, "plane wall " + std::to_string(planes_.size()));
  // Plane bits come first: shift cylinder history and touch bits up by one.
  const int P = static_cast<int>(planes_.size());
  planes_.push_back(w);
  plane_loads_.emplace_back();
  wall_shear_.insert(wall_shear_.begin() + P, std::vector<Vec3>(p_.size(), Vec3::Zero()));
  for (auto& t : wall_touch_) {
    const std::uint32_t low = t & ((1u << P) - 1u);
    t = low | ((t & ~((1u << P) - 1u)) << 1);
  }
  list_valid_ = false;
  return P;
}

int DemSystem::add_cylinder_wall(const CylinderWall& w) {
  if (planes_.size() + cylinders_.size() >= 32) throw Error("add_cylinder_wall: at most 32 walls");
  validate(w, "cylinder wall " + std::to_string(cylinders_.size()));
  cylinders_.push_back(w);
  cylinder_loads_.emplace_back();
  wall_shear_.emplace_back(p_.size(), Vec3::Zero());
  list_valid_ = false;
  return static_cast<int>(cylinders_.size()) - 1;
}

// ---------------------------------------------------------------- neighbour list

void DemSystem::build_list_from(const std::vector<Vec3>& ref) {
  const int n = p_.size();
  for (int m = 0; m < table_size_; ++m) validate(materials_[m], "material " + std::to_string(m));
  if (skin_ <= 0.0) {
    if (config_.skin >= 0.0) {
      skin_ = config_.skin;
    } else {
      double s = 0.0;
      for (double r : p_.radius) s += r;
      skin_ = n > 0 ? 0.1 * s / n : 0.0;
    }
  }
  NeighbourList fresh = build_neighbour_list(ref, p_.radius, skin_, exclusions_, working_threads());
  if (std::find(table_set_.begin(), table_set_.end(), no_contact) != table_set_.end()) {
    // Drop pairs of materials that never interact (rows stay sorted).
    NeighbourList kept;
    kept.row_start.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) {
      for (int q = fresh.row_start[i]; q < fresh.row_start[i + 1]; ++q)
        if (interacts(p_.material[i], p_.material[fresh.partner[q]])) kept.partner.push_back(fresh.partner[q]);
      kept.row_start[i + 1] = kept.pairs();
    }
    fresh = std::move(kept);
  }
  // Carry shear history over: both lists have sorted rows.
  std::vector<Vec3> shear(fresh.pairs(), Vec3::Zero());
  if (list_.row_start.size() == static_cast<std::size_t>(n) + 1) {
    for (int i = 0; i < n; ++i) {
      int a = list_.row_start[i];
      const int ae = list_.row_start[i + 1];
      for (int q = fresh.row_start[i]; q < fresh.row_start[i + 1] && a < ae; ++q) {
        while (a < ae && list_.partner[a] < fresh.partner[q]) ++a;
        if (a < ae && list_.partner[a] == fresh.partner[q]) shear[q] = shear_[a];
      }
    }
  }
  list_ = std::move(fresh);
  shear_ = std::move(shear);
  // Per-particle constants of the sweeps (masses only change with an invalidated list).
  inv_mass_.resize(n);
  inv_inertia_.resize(n);
  gravity_mass_.resize(n);
  any_local_damping_ = false;
  for (int i = 0; i < n; ++i) {
    const Material& mat = materials_[p_.material[i]];
    inv_mass_[i] = 1.0 / p_.mass[i];
    inv_inertia_[i] = 1.0 / p_.inertia[i];
    gravity_mass_[i] = p_.mass[i] / mat.density_scale;
    any_local_damping_ = any_local_damping_ || mat.local_damping > 0.0;
  }
  reference_ = ref;
  // Per-entry coefficients: meff and dashpots do not change while the list lives.
  coeffs_.resize(list_.pairs());
  for (int i = 0; i < n; ++i)
    for (int q = list_.row_start[i]; q < list_.row_start[i + 1]; ++q) {
      const int j = list_.partner[q];
      const LinearContactParams& c = contact_params(p_.material[i], p_.material[j]);
      const double meff = effective_mass(p_.mass[i], p_.mass[j]);
      coeffs_[q] = {c.normal_stiffness, c.shear_stiffness, c.friction,
                    normal_damping_coefficient(c, meff), shear_damping_coefficient(c, meff)};
    }
  for (const PlaneWall& w : planes_)
    for (int m : used_materials()) (void)contact_params(w.material, m);
  for (const CylinderWall& w : cylinders_)
    for (int m : used_materials()) (void)contact_params(w.material, m);
  // Wall candidates: walls within r + skin now (particles and walls may each move skin / 2).
  wall_candidates_.assign(n, 0);
  plane_built_.resize(planes_.size());
  cylinder_built_.resize(cylinders_.size());
  for (std::size_t k = 0; k < planes_.size(); ++k) plane_built_[k] = planes_[k].normal.dot(planes_[k].point);
  for (std::size_t k = 0; k < cylinders_.size(); ++k) cylinder_built_[k] = cylinders_[k].radius;
  const int P = static_cast<int>(planes_.size());
  for (int i = 0; i < n; ++i) {
    const double reach = p_.radius[i] + skin_;
    for (int k = 0; k < P; ++k)
      if (interacts(planes_[k].material, p_.material[i]) && ref[i].dot(planes_[k].normal) - plane_built_[k] < reach)
        wall_candidates_[i] |= 1u << k;
    for (std::size_t k = 0; k < cylinders_.size(); ++k) {
      const CylinderWall& c = cylinders_[k];
      if (!interacts(c.material, p_.material[i])) continue;
      const Vec3 rel = ref[i] - c.axis_point;
      if (c.radius - (rel - rel.dot(c.axis) * c.axis).norm() < reach) wall_candidates_[i] |= 1u << (P + k);
    }
  }
  list_valid_ = true;
  ++builds_;
  dt_critical_ = estimate_critical_time_step();
}

std::vector<int> DemSystem::used_materials() const {
  std::vector<unsigned char> used(table_size_, 0);
  for (int m : p_.material) used[m] = 1;
  std::vector<int> out;
  for (int m = 0; m < table_size_; ++m)
    if (used[m]) out.push_back(m);
  return out;
}

double DemSystem::estimate_critical_time_step() const {
  std::vector<SpringLink> links;
  const int n = p_.size();
  for (int i = 0; i < n; ++i)
    for (int q = list_.row_start[i]; q < list_.row_start[i + 1]; ++q) {
      const int j = list_.partner[q];
      const Vec3 d = p_.position[i] - p_.position[j];
      const double len = d.norm();
      if (len > 0.0) links.push_back({i, j, d / len, coeffs_[q].kn, coeffs_[q].kt});
    }
  for (const Bond& b : bonds_) {
    if (b.broken) continue;
    const Vec3 d = p_.position[b.i] - p_.position[b.j];
    const double len = d.norm();
    const BondParams& bp = bond_params_[b.params];
    if (len > 0.0) links.push_back({b.i, b.j, d / len, bp.normal_stiffness, bp.shear_stiffness});
  }
  for (int i = 0; i < n; ++i) {
    const double reach = p_.radius[i] + skin_;
    for (const PlaneWall& w : planes_) {
      if (!w.enabled || !interacts(w.material, p_.material[i]) || (p_.position[i] - w.point).dot(w.normal) >= reach) continue;
      const LinearContactParams& c = contact_params(w.material, p_.material[i]);
      links.push_back({i, -1, w.normal, c.normal_stiffness, c.shear_stiffness});
    }
    for (const CylinderWall& w : cylinders_) {
      const Vec3 rel = p_.position[i] - w.axis_point;
      const Vec3 rad = rel - rel.dot(w.axis) * w.axis;
      const double rho = rad.norm();
      if (!w.enabled || !interacts(w.material, p_.material[i]) || rho == 0.0 || w.radius - rho >= reach) continue;
      const LinearContactParams& c = contact_params(w.material, p_.material[i]);
      links.push_back({i, -1, rad / rho, c.normal_stiffness, c.shear_stiffness});
    }
  }
  return dem::critical_time_step(p_, links);
}

double DemSystem::critical_time_step() {
  if (!list_valid_) build_list_from(p_.position);
  return dt_critical_;
}

// ---------------------------------------------------------------- forces

// Pair contacts of one block of rows: touching pairs are collected into SoA batches,
// evaluated by the vectorized law, then scattered in ascending pair order (a partner owned by
// another thread, at or beyond owned_end, goes to `ghosts` instead).
template <bool Track>
void DemSystem::pair_rows(int b, double dt, bool update, int owned_end, std::vector<Ghost>& ghosts, Sums& s,
                          LinearContactBatch& B) {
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
  auto flush = [&] {
    linear_contact_batch(B, dt, update, Track);
    for (int k = 0; k < B.size; ++k) {
      const int q = B.pair[k];
      shear[q] = Vec3(B.sx[k], B.sy[k], B.sz[k]);
      if constexpr (Track) {
        s.viscous += B.dvisc[k];
        s.friction += B.dfric[k];
      }
      const int i = B.i[k], j = B.j[k];
      double* fi = f[i].data();
      double* ti = t[i].data();
      const double ri = r[i];
      fi[0] += B.fx[k];
      fi[1] += B.fy[k];
      fi[2] += B.fz[k];
      ti[0] -= ri * B.ax[k];
      ti[1] -= ri * B.ay[k];
      ti[2] -= ri * B.az[k];
      if (j < owned_end) {
        double* fj = f[j].data();
        double* tj = t[j].data();
        const double rj = r[j];
        fj[0] -= B.fx[k];
        fj[1] -= B.fy[k];
        fj[2] -= B.fz[k];
        tj[0] -= rj * B.ax[k];
        tj[1] -= rj * B.ay[k];
        tj[2] -= rj * B.az[k];
      } else {  // j belongs to another thread: added after the barrier, in this order
        ghosts.push_back({j, {B.fx[k], B.fy[k], B.fz[k]}, {B.ax[k], B.ay[k], B.az[k]}});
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
      const int k = B.size++;
      const double* vj = v[j].data();
      const double* wj = w[j].data();
      const LinearContactCoeffs& c = coeffs[q];
      B.pair[k] = q;
      B.i[k] = i;
      B.j[k] = j;
      B.dx[k] = dx;
      B.dy[k] = dy;
      B.dz[k] = dz;
      B.rsq[k] = rsq;
      B.radsum[k] = radsum;
      B.dvx[k] = vi0 - vj[0];
      B.dvy[k] = vi1 - vj[1];
      B.dvz[k] = vi2 - vj[2];
      B.spx[k] = sw0 + rj * wj[0];
      B.spy[k] = sw1 + rj * wj[1];
      B.spz[k] = sw2 + rj * wj[2];
      B.kn[k] = c.kn;
      B.kt[k] = c.kt;
      B.mu[k] = c.mu;
      B.cn[k] = c.cn;
      B.ct[k] = c.ct;
      B.shear_damping = B.shear_damping || c.ct != 0.0;
      B.sx[k] = shear[q][0];
      B.sy[k] = shear[q][1];
      B.sz[k] = shear[q][2];
      if (B.size == LinearContactBatch::capacity) flush();
    }
  }
  if (B.size > 0) flush();
}

// One wall contact of particle i (normal nrm from the wall to the particle, gap dist < r_i).
template <bool Track>
[[gnu::always_inline]] inline void DemSystem::wall_contact(int i, int mat, const Vec3& nrm, double dist,
                                                           const Vec3& vw, double dt, bool update,
                                                           Vec3& sh, double* f, double* t,
                                                           WallLoad& load, Sums& s) {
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
[[gnu::always_inline]] inline void DemSystem::particle_loads(int i, double dt, bool update, WallLoad* loads, Sums& s) {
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
        wall_contact<Track>(i, pw.material, pw.normal, gap, pw.velocity, dt, update, wall_shear_[k][i], f, t,
                            loads[k], s);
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
        wall_contact<Track>(i, cw.material, nrm, gap, vw, dt, update, wall_shear_[k][i], f, t, loads[k], s);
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

// Local damping and the second half kick of particle i.
template <bool Track>
[[gnu::always_inline]] inline void DemSystem::finish_particle(int i, double dt, Sums& s) {
  const double alpha = any_local_damping_ ? materials_[p_.material[i]].local_damping : 0.0;
  if (alpha > 0.0) {
    Vec3& f = p_.force[i];
    Vec3& t = p_.torque[i];
    const Vec3& v = p_.velocity[i];
    const Vec3& w = p_.angular_velocity[i];
    const std::uint8_t fx = p_.fixity[i];
    for (int d = 0; d < 3; ++d) {
      if (!(fx & (fix_x << d)) && v[d] != 0.0) {
        const double df = alpha * std::abs(f[d]);
        f[d] -= std::copysign(df, v[d]);  // Cundall: oppose the velocity, scale with |F|
        if constexpr (Track) s.local += df * std::abs(v[d]) * dt;
      }
      if (!(fx & (fix_rx << d)) && w[d] != 0.0) {
        const double dt_ = alpha * std::abs(t[d]);
        t[d] -= std::copysign(dt_, w[d]);
        if constexpr (Track) s.local += dt_ * std::abs(w[d]) * dt;
      }
    }
  }
  kick(p_, i, 0.5 * dt * inv_mass_[i], 0.5 * dt * inv_inertia_[i], config_.radial_axis_point, config_.radial_axis);
  (void)s;
}

template <bool Track>
void DemSystem::evaluate(double dt, bool update, bool zeroed, bool fuse_kick) {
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
  // the owner after the barrier, in thread then pair order. Deterministic for a given
  // thread count (one thread: plain serial scatter).
  if (static_cast<int>(ghosts_.size()) < nt) ghosts_.resize(nt);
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
    for (int b = b0; b < b1; ++b) pair_rows<Track>(b, dt, update, hi, ghosts_[t], sums_[b], batch_[t]);
#pragma omp barrier
    for (int u = 0; u < t; ++u)
      for (const Ghost& g : ghosts_[u]) {
        if (g.j < lo || g.j >= hi) continue;
        const double rj = p_.radius[g.j];
        double* fj = p_.force[g.j].data();
        double* tj = p_.torque[g.j].data();
        for (int d = 0; d < 3; ++d) {
          fj[d] -= g.f[d];
          tj[d] -= rj * g.a[d];
        }
      }
    for (int b = b0; b < b1; ++b) {
      const int i_end = std::min(n, (b + 1) * kBlock);
      for (int i = b * kBlock; i < i_end; ++i) {
        particle_loads<Track>(i, dt, update, wall_partial_.data() + static_cast<std::size_t>(b) * W, sums_[b]);
        if (fuse_kick) finish_particle<Track>(i, dt, sums_[b]);
      }
    }
  }
  if (!bonds_.empty()) bond_forces(dt, update);
  if (hook_) hook_(p_, time_);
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
    if (k < P) {
      L.stress = L.normal_force / planes_[k].area;
      plane_loads_[k] = L;
    } else {
      const CylinderWall& c = cylinders_[k - P];
      L.stress = L.normal_force / (2.0 * std::numbers::pi * c.radius * c.height);
      cylinder_loads_[k - P] = L;
    }
  }
}

void DemSystem::bond_forces(double dt, bool update) {
  const int nbnd = static_cast<int>(bonds_.size());
  bond_force_.resize(nbnd);
  bond_arm_.resize(nbnd);
  bond_diss_.resize(nbnd);
  bond_state_.resize(nbnd);
#pragma omp parallel for num_threads(working_threads()) schedule(static) if (nbnd > 4096)
  for (int k = 0; k < nbnd; ++k) {
    Bond& b = bonds_[k];
    bond_state_[k] = 0;
    if (b.broken) continue;
    const BondParams& bp = bond_params_[b.params];
    const Vec3 d = p_.position[b.i] - p_.position[b.j];
    const double len = d.norm();
    const double meff = effective_mass(p_.mass[b.i], p_.mass[b.j]);
    const double cn = 2.0 * bp.normal_damping_ratio * std::sqrt(meff * bp.normal_stiffness);
    const double cs = 2.0 * bp.shear_damping_ratio * std::sqrt(meff * bp.shear_stiffness);
    const BondForce bf = bond_force(bp.normal_stiffness, bp.shear_stiffness, cn, cs, b.rest_length,
                                    d / len, len, p_.velocity[b.i] - p_.velocity[b.j],
                                    p_.radius[b.i] * p_.angular_velocity[b.i] +
                                        p_.radius[b.j] * p_.angular_velocity[b.j],
                                    dt, update, b.shear);
    bond_force_[k] = bf.force;
    bond_arm_[k] = bf.torque_arm;
    bond_diss_[k] = bf.dissipated_viscous;
    const bool breaks = bf.normal_force > bp.normal_strength || bf.shear_force > bp.shear_strength;
    bond_state_[k] = breaks ? 2 : 1;
  }
  bool any_broken = false;
  for (int k = 0; k < nbnd; ++k) {  // serial scatter in bond order: deterministic
    if (bond_state_[k] == 0) continue;
    Bond& b = bonds_[k];
    if (bond_state_[k] == 2) {
      if (update) {
        b.broken = true;
        any_broken = true;
      }
      continue;
    }
    p_.force[b.i] += bond_force_[k];
    p_.force[b.j] -= bond_force_[k];
    p_.torque[b.i] -= p_.radius[b.i] * bond_arm_[k];
    p_.torque[b.j] -= p_.radius[b.j] * bond_arm_[k];
    if (config_.track_energy && update) acc_.dissipated_viscous += bond_diss_[k];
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

// ---------------------------------------------------------------- time stepping

void DemSystem::check_time_step(double dt) const {
  if (!std::isfinite(dt) || !(dt > 0.0)) reject("step", "dt", dt, "s", "finite and > 0");
  if (dt > dt_critical_) {
    std::ostringstream s;
    s.precision(6);
    s << "time step dt = " << dt << " s is above the critical estimate " << dt_critical_
      << " s (from masses and contact/bond stiffnesses, time_step.hpp); use dt <= safety * "
         "critical_time_step() with safety < 1";
    throw Error(s.str());
  }
}

// First half kick and drift of one block: scalar code on raw pointers (no Eigen packets
// mixed with scalar stores, which stall store forwarding). Free particles take the fast path.
template <bool Track>
void DemSystem::first_half(int b, double dt, bool zero, double& dmax, int& bad) {
  const int n = p_.size();
  const int i_end = std::min(n, (b + 1) * kBlock);
  const double h = 0.5 * dt;
  double* __restrict x = p_.position.data()->data();
  double* __restrict v = p_.velocity.data()->data();
  double* __restrict w = p_.angular_velocity.data()->data();
  double* __restrict f = p_.force.data()->data();
  double* __restrict t = p_.torque.data()->data();
  const double* __restrict ref = reference_.data()->data();
  const double* __restrict im = inv_mass_.data();
  const double* __restrict ii = inv_inertia_.data();
  const std::uint8_t* __restrict fix = p_.fixity.data();
  double dm = 0.0;
  for (int i = b * kBlock; i < i_end; ++i) {
    const int k = 3 * i;
    if (fix[i] == 0) {
      const double hm = h * im[i], hi = h * ii[i];
      for (int d = 0; d < 3; ++d) {
        v[k + d] += hm * f[k + d];
        w[k + d] += hi * t[k + d];
      }
    } else {
      kick(p_, i, h * im[i], h * ii[i], config_.radial_axis_point, config_.radial_axis);
    }
    double d2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double dx = dt * v[k + d];
      if constexpr (Track) {
        sums_[b].gravity += gravity_mass_[i] * config_.gravity[d] * dx;
        sums_[b].external += p_.external_force[i][d] * dx + p_.external_torque[i][d] * dt * w[k + d];
      }
      x[k + d] += dx;
      const double e = x[k + d] - ref[k + d];
      d2 += e * e;
    }
    dm = d2 > dm ? d2 : dm;
    if (!(d2 < std::numeric_limits<double>::infinity())) bad = std::min(bad, i);  // NaN or inf
    if (zero)
      for (int d = 0; d < 3; ++d) f[k + d] = t[k + d] = 0.0;
  }
  dmax = dm;
}

void DemSystem::step(double dt) {
  if (!std::isfinite(dt) || !(dt > 0.0)) reject("step", "dt", dt, "s", "finite and > 0");
  if (!forces_current_ || !list_valid_) compute_forces();
  check_time_step(dt);
  const int n = p_.size();
  const int nb = block_count(n);
  const int nt = working_threads();
  const bool track = config_.track_energy;
  const bool zero = true;
  const double half_skin2 = 0.25 * skin_ * skin_;
  std::vector<double> disp(nb, 0.0);
  std::vector<int> bad(nb, std::numeric_limits<int>::max());
  if (track) sums_.assign(nb, Sums{});
#pragma omp parallel for num_threads(nt) schedule(static) if (nt > 1)
  for (int b = 0; b < nb; ++b) {
    if (track)
      first_half<true>(b, dt, zero, disp[b], bad[b]);
    else
      first_half<false>(b, dt, zero, disp[b], bad[b]);
  }
  if (track) accumulate(sums_);
  // A non-finite position (velocity or force blew up in the previous step) stops the run.
  const int first_bad = *std::min_element(bad.begin(), bad.end());
  if (first_bad != std::numeric_limits<int>::max()) {
    std::ostringstream m;
    m.precision(6);
    m << "DEM blow-up: particle " << first_bad << " has a non-finite position at step " << step_ + 1
      << " (t = " << time_ + dt << " s); position (" << p_.position[first_bad].transpose() << "), velocity ("
      << p_.velocity[first_bad].transpose() << "), force (" << p_.force[first_bad].transpose()
      << "); reduce dt or check stiffness/mass";
    throw Error(m.str());
  }
  for (PlaneWall& w : planes_) w.point += dt * w.velocity;
  for (CylinderWall& w : cylinders_) w.radius += dt * w.radial_velocity;
  time_ += dt;
  ++step_;
  const double dmax = nb > 0 ? *std::max_element(disp.begin(), disp.end()) : 0.0;
  bool zeroed = zero;
  bool walls_moved = false;  // a wall that moved skin / 2 since the build may meet non-candidates
  for (std::size_t k = 0; k < planes_.size() && list_valid_; ++k)
    walls_moved = walls_moved || std::abs(planes_[k].normal.dot(planes_[k].point) - plane_built_[k]) > 0.5 * skin_;
  for (std::size_t k = 0; k < cylinders_.size() && list_valid_; ++k)
    walls_moved = walls_moved || std::abs(cylinders_[k].radius - cylinder_built_[k]) > 0.5 * skin_;
  if (dmax > half_skin2 || !list_valid_ || walls_moved) {
    build_list_from(p_.position);
    check_time_step(dt);
  }
  const bool fuse = bonds_.empty() && !hook_;
  if (track)
    evaluate<true>(dt, true, zeroed, fuse);
  else
    evaluate<false>(dt, true, zeroed, fuse);
  if (!fuse) {
#pragma omp parallel for num_threads(nt) schedule(static) if (nt > 1)
    for (int b = 0; b < nb; ++b) {
      const int i_end = std::min(n, (b + 1) * kBlock);
      for (int i = b * kBlock; i < i_end; ++i) {
        if (track)
          finish_particle<true>(i, dt, sums_[b]);
        else
          finish_particle<false>(i, dt, sums_[b]);
      }
    }
  }
  // sums_ now holds this evaluation's block sums (pass A's were accumulated above).
  if (track) {
    for (Sums& s : sums_) s.gravity = s.external = 0.0;
    accumulate(sums_);
  }
  forces_current_ = true;
  // Servo speeds for the next step.
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    PlaneWall& w = planes_[k];
    if (!w.servo.enabled) continue;
    const double s = servo_speed(w.servo, plane_loads_[k], w.area, dt);
    w.velocity += (s - w.velocity.dot(w.normal)) * w.normal;
  }
  for (std::size_t k = 0; k < cylinders_.size(); ++k) {
    CylinderWall& w = cylinders_[k];
    if (!w.servo.enabled) continue;
    const double area = 2.0 * std::numbers::pi * w.radius * w.height;
    w.radial_velocity = -servo_speed(w.servo, cylinder_loads_[k], area, dt);
  }
}

void DemSystem::run(std::int64_t steps, double dt) {
  for (std::int64_t s = 0; s < steps; ++s) step(dt);
}

// ---------------------------------------------------------------- measurements

std::vector<ContactView> DemSystem::contacts() const {
  std::vector<ContactView> out;
  if (!list_valid_) return out;
  const int n = p_.size();
  for (int i = 0; i < n; ++i)
    for (int q = list_.row_start[i]; q < list_.row_start[i + 1]; ++q) {
      const int j = list_.partner[q];
      const Vec3 d = p_.position[i] - p_.position[j];
      const double radsum = p_.radius[i] + p_.radius[j];
      const double rsq = d.squaredNorm();
      if (rsq >= radsum * radsum) continue;
      const double dist = std::sqrt(rsq);
      ContactView c;
      c.i = i;
      c.j = j;
      c.branch = d;
      c.normal = d / dist;
      c.overlap = radsum - dist;
      Vec3 sh = shear_[q];
      const LinearContactForce f =
          linear_contact(coeffs_[q], c.normal, c.overlap, p_.velocity[i] - p_.velocity[j],
                         p_.radius[i] * p_.angular_velocity[i] + p_.radius[j] * p_.angular_velocity[j],
                         0.0, false, sh);
      c.normal_force = f.normal_force;
      c.shear_force = Vec3(f.force[0], f.force[1], f.force[2]) - f.normal_force * c.normal;
      out.push_back(c);
    }
  return out;
}

int DemSystem::pair_contact_count() const {
  if (!list_valid_) return 0;
  int count = 0;
  const int n = p_.size();
  for (int i = 0; i < n; ++i)
    for (int q = list_.row_start[i]; q < list_.row_start[i + 1]; ++q) {
      const int j = list_.partner[q];
      const double radsum = p_.radius[i] + p_.radius[j];
      if ((p_.position[i] - p_.position[j]).squaredNorm() < radsum * radsum) ++count;
    }
  return count;
}

int DemSystem::wall_contact_count() const {
  int c = 0;
  for (const WallLoad& l : plane_loads_) c += l.contacts;
  for (const WallLoad& l : cylinder_loads_) c += l.contacts;
  return c;
}

std::vector<BondView> DemSystem::bond_views() const {
  std::vector<BondView> out;
  out.reserve(bonds_.size());
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const Bond& b = bonds_[k];
    const BondParams& bp = bond_params_[b.params];
    BondView v;
    v.bond = static_cast<int>(k);
    v.i = b.i;
    v.j = b.j;
    v.length = (p_.position[b.i] - p_.position[b.j]).norm();
    v.broken = b.broken;
    v.normal_force = b.broken ? 0.0 : bp.normal_stiffness * (v.length - b.rest_length);
    v.shear_force = b.broken ? Vec3::Zero().eval() : (-bp.shear_stiffness * b.shear).eval();
    out.push_back(v);
  }
  return out;
}

double DemSystem::kinetic_energy() const {
  const EnergyBook e = energy();
  return e.kinetic();
}

EnergyBook DemSystem::energy() const {
  EnergyBook e = acc_;
  const int n = p_.size();
  for (int i = 0; i < n; ++i) {
    e.kinetic_translation += 0.5 * p_.mass[i] * p_.velocity[i].squaredNorm();
    e.kinetic_rotation += 0.5 * p_.inertia[i] * p_.angular_velocity[i].squaredNorm();
  }
  if (list_valid_) {
    for (int i = 0; i < n; ++i)
      for (int q = list_.row_start[i]; q < list_.row_start[i + 1]; ++q) {
        const int j = list_.partner[q];
        const double radsum = p_.radius[i] + p_.radius[j];
        const double dist = (p_.position[i] - p_.position[j]).norm();
        if (dist >= radsum) continue;
        e.contact_spring += 0.5 * coeffs_[q].kn * (radsum - dist) * (radsum - dist) +
                            0.5 * coeffs_[q].kt * shear_[q].squaredNorm();
      }
  }
  const int P = static_cast<int>(planes_.size());
  for (int i = 0; i < n; ++i) {
    const double ri = p_.radius[i];
    for (int k = 0; k < P; ++k) {
      const PlaneWall& w = planes_[k];
      const double d = (p_.position[i] - w.point).dot(w.normal);
      if (!w.enabled || !interacts(w.material, p_.material[i]) || d >= ri) continue;
      const LinearContactParams& c = table_[w.material * table_size_ + p_.material[i]];
      e.contact_spring += 0.5 * c.normal_stiffness * (ri - d) * (ri - d) +
                          0.5 * c.shear_stiffness * wall_shear_[k][i].squaredNorm();
    }
    for (std::size_t k = 0; k < cylinders_.size(); ++k) {
      const CylinderWall& w = cylinders_[k];
      const Vec3 rel = p_.position[i] - w.axis_point;
      const double rho = (rel - rel.dot(w.axis) * w.axis).norm();
      const double d = w.radius - rho;
      if (!w.enabled || !interacts(w.material, p_.material[i]) || d >= ri) continue;
      const LinearContactParams& c = table_[w.material * table_size_ + p_.material[i]];
      e.contact_spring += 0.5 * c.normal_stiffness * (ri - d) * (ri - d) +
                          0.5 * c.shear_stiffness * wall_shear_[P + k][i].squaredNorm();
    }
  }
  for (const Bond& b : bonds_) {
    if (b.broken) continue;
    const BondParams& bp = bond_params_[b.params];
    const double s = (p_.position[b.i] - p_.position[b.j]).norm() - b.rest_length;
    e.bond_spring += 0.5 * bp.normal_stiffness * s * s + 0.5 * bp.shear_stiffness * b.shear.squaredNorm();
  }
  return e;
}

Eigen::Vector3d DemSystem::linear_momentum() const {
  Vec3 m = Vec3::Zero();
  for (int i = 0; i < p_.size(); ++i) m += p_.mass[i] * p_.velocity[i];
  return m;
}

Eigen::Vector3d DemSystem::angular_momentum() const {
  Vec3 l = Vec3::Zero();
  for (int i = 0; i < p_.size(); ++i)
    l += p_.mass[i] * p_.position[i].cross(p_.velocity[i]) + p_.inertia[i] * p_.angular_velocity[i];
  return l;
}

// ---------------------------------------------------------------- checkpoint

DemState DemSystem::get_state() const {
  DemState s;
  s.config = config_;
  s.time = time_;
  s.step = step_;
  s.particles = p_;
  s.materials = materials_;
  s.contact_table_size = table_size_;
  s.contact_table = table_;
  s.contact_table_set = table_set_;
  s.bond_params = bond_params_;
  s.bonds = bonds_;
  s.plane_walls = planes_;
  s.cylinder_walls = cylinders_;
  s.plane_wall_loads = plane_loads_;
  s.cylinder_wall_loads = cylinder_loads_;
  if (list_valid_) {
    for (int i = 0; i < p_.size(); ++i)
      for (int q = list_.row_start[i]; q < list_.row_start[i + 1]; ++q) {
        const int j = list_.partner[q];
        const double radsum = p_.radius[i] + p_.radius[j];
        const bool touching = (p_.position[i] - p_.position[j]).squaredNorm() < radsum * radsum;
        if (touching || !shear_[q].isZero(0.0)) s.contacts.push_back({i, j, shear_[q]});
      }
    s.neighbour_reference = reference_;
    s.skin = skin_;
  }
  for (std::size_t k = 0; k < wall_shear_.size(); ++k)
    for (int i = 0; i < p_.size(); ++i)
      if ((wall_touch_[i] >> k & 1u) || !wall_shear_[k][i].isZero(0.0))
        s.wall_contacts.push_back({static_cast<int>(k), i, wall_shear_[k][i]});
  s.forces_current = forces_current_;
  s.energy = acc_;
  return s;
}

void DemSystem::put_state(const DemState& s) {
  const int n = s.particles.size();
  if (s.contact_table_size != static_cast<int>(s.materials.size()) ||
      s.contact_table.size() != static_cast<std::size_t>(s.contact_table_size * s.contact_table_size) ||
      s.contact_table_set.size() != s.contact_table.size())
    throw Error("put_state: contact table size does not match the number of materials");
  config_ = s.config;
  time_ = s.time;
  step_ = s.step;
  p_ = s.particles;
  materials_ = s.materials;
  table_size_ = s.contact_table_size;
  table_ = s.contact_table;
  table_set_ = s.contact_table_set;
  bond_params_ = s.bond_params;
  bonds_ = s.bonds;
  planes_ = s.plane_walls;
  cylinders_ = s.cylinder_walls;
  plane_loads_ = s.plane_wall_loads;
  cylinder_loads_ = s.cylinder_wall_loads;
  plane_loads_.resize(planes_.size());
  cylinder_loads_.resize(cylinders_.size());
  const std::size_t W = planes_.size() + cylinders_.size();
  wall_shear_.assign(W, std::vector<Vec3>(n, Vec3::Zero()));
  wall_touch_.assign(n, 0);
  for (const WallContactHistory& c : s.wall_contacts) {
    if (c.wall < 0 || static_cast<std::size_t>(c.wall) >= W || c.particle < 0 || c.particle >= n)
      throw Error("put_state: wall contact (" + std::to_string(c.wall) + ", " +
                  std::to_string(c.particle) + ") out of range");
    wall_shear_[c.wall][c.particle] = c.shear;
    wall_touch_[c.particle] |= 1u << c.wall;
  }
  rebuild_exclusions();
  acc_ = s.energy;
  list_ = NeighbourList{};
  shear_.clear();
  list_valid_ = false;
  if (!s.neighbour_reference.empty()) {
    if (static_cast<int>(s.neighbour_reference.size()) != n)
      throw Error("put_state: neighbour_reference has the wrong size");
    skin_ = s.skin;
    build_list_from(s.neighbour_reference);
    // History by (i, j): contacts sorted like the list rows.
    std::vector<ContactHistory> cs = s.contacts;
    std::sort(cs.begin(), cs.end(), [](const ContactHistory& a, const ContactHistory& b) {
      return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
    std::size_t a = 0;
    for (int i = 0; i < n && a < cs.size(); ++i)
      for (int q = list_.row_start[i]; q < list_.row_start[i + 1] && a < cs.size(); ++q) {
        while (a < cs.size() && (cs[a].i < i || (cs[a].i == i && cs[a].j < list_.partner[q]))) ++a;
        if (a < cs.size() && cs[a].i == i && cs[a].j == list_.partner[q]) shear_[q] = cs[a].shear;
      }
  }
  forces_current_ = s.forces_current && list_valid_;
}

}  // namespace flexmem::dem
