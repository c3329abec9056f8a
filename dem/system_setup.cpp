// DemSystem set-up: configuration checks, materials, contact table, particles, bonds, walls,
// force contributors.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/validate_value.hpp"
#include "dem/system_kernels.hpp"

namespace flexmem::dem {

namespace {

std::string pair_name(int a, int b) {
  return "contact (material " + std::to_string(a) + ", material " + std::to_string(b) + ")";
}

}  // namespace

DemSystem::DemSystem(const DemConfig& c) : config_(c) {
  if (config_.threads < 0) reject("DemConfig", "threads", config_.threads, "", ">= 0 (0: OpenMP default)");
  if (!config_.gravity.allFinite()) throw Error("DemConfig: gravity must be finite");
  if (std::isnan(config_.skin) || std::isinf(config_.skin))
    reject("DemConfig", "skin", config_.skin, "m", "finite (< 0: automatic)");
  if (!config_.radial_axis.allFinite() || std::abs(config_.radial_axis.norm() - 1.0) > 1e-12)
    throw Error("DemConfig: radial_axis must be a unit vector");
}

DemSystem::DemSystem(const DemState& s) : DemSystem(s.config) { put_state(s); }

void DemSystem::set_threads(int threads) {
  if (threads < 0) reject("DemConfig", "threads", threads, "", ">= 0 (0: OpenMP default)");
  config_.threads = threads;
}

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

ForceRegistration DemSystem::add_force_contributor(std::string name, ForceContributor contributor, int order,
                                                   ContributorStiffness stiffness, ContributorDashpots dashpots) {
  if (!contributors_) contributors_ = std::make_shared<ForceContributors>();
  const bool stiff = static_cast<bool>(stiffness);
  ForceRegistration r = contributors_->add(std::move(name), std::move(contributor), order, std::move(stiffness),
                                              std::move(dashpots));
  if (stiff && list_valid_) dt_critical_ = estimate_critical_time_step();  // counts from now, not from the next build
  return r;
}

std::vector<std::string> DemSystem::force_contributor_names() const {
  return contributors_ ? contributors_->names() : std::vector<std::string>{};
}

}  // namespace flexmem::dem
