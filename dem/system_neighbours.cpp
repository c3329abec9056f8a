// DemSystem neighbour list: bond exclusions, list builds with shear history carried over,
// wall candidates, and the critical time step estimate of each build.
#include "dem/system.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace flexmem::dem {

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
  // Bodies grouped by material: pairs of materials that never interact are not searched, and
  // membrane balls meet each other on a grid of their own size (neighbour_grid.hpp).
  std::vector<unsigned char> interacting(table_set_.size());
  for (std::size_t k = 0; k < table_set_.size(); ++k) interacting[k] = table_set_[k] != no_contact;
  const SearchGroups groups{p_.material, table_size_, interacting};
  NeighbourList fresh = build_neighbour_list(ref, p_.radius, skin_, exclusions_, working_threads(), groups);
  // Carry shear history over (from the bulk list or the lattice rows), then split off the pairs
  // with a lattice body (system_lattice.cpp).
  std::vector<Vec3> shear(fresh.pairs(), Vec3::Zero());
  if (list_.row_start.size() == static_cast<std::size_t>(n) + 1)
    for (int i = 0; i < n; ++i)
      for (int q = fresh.row_start[i]; q < fresh.row_start[i + 1]; ++q)
        if (const Vec3* old = pair_shear(i, fresh.partner[q])) shear[q] = *old;
  split_lattice_pairs(fresh, shear);
  reference_ = ref;
  radius_built_ = p_.radius;
  growth_ = 0.0;
  refresh_mass_constants();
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

// What the masses set, for the list as it is: the sweeps' per-body constants (masses change only
// with a rebuild or radii_changed()), the dashpots of every list entry and of every bond.
void DemSystem::refresh_mass_constants() {
  const int n = p_.size();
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
  // Per-entry coefficients: meff and the dashpots.
  auto coeffs_of = [&](int i, int j) {
    const LinearContactParams& c = contact_params(p_.material[i], p_.material[j]);
    const double meff = effective_mass(p_.mass[i], p_.mass[j]);
    return LinearContactCoeffs{c.normal_stiffness, c.shear_stiffness, c.friction,
                               normal_damping_coefficient(c, meff), shear_damping_coefficient(c, meff)};
  };
  coeffs_.resize(list_.pairs());
  for (int i = 0; i < n; ++i)
    for (int q = list_.row_start[i]; q < list_.row_start[i + 1]; ++q) coeffs_[q] = coeffs_of(i, list_.partner[q]);
  lattice_.coeffs.resize(lattice_.rows.pairs());
  for (int j = 0; j + 1 < static_cast<int>(lattice_.rows.row_start.size()); ++j)
    for (int q = lattice_.rows.row_start[j]; q < lattice_.rows.row_start[j + 1]; ++q)
      lattice_.coeffs[q] = coeffs_of(lattice_.rows.partner[q], j);
  build_bond_stream();
}

void DemSystem::radii_changed() {
  if (!list_valid_) return;
  double growth = 0.0;
  for (int i = 0; i < p_.size(); ++i) growth = std::max(growth, p_.radius[i] - radius_built_[i]);
  forces_current_ = false;
  // Kept while the growth has used at most half of the skin / 2 that a pair may close; the step
  // rebuilds once growth + displacement reach skin / 2 (system_step.cpp).
  if (!(growth <= 0.25 * skin_)) {
    list_valid_ = false;
    return;
  }
  growth_ = growth;
  refresh_mass_constants();
  dt_critical_ = estimate_critical_time_step();
}

// The shear history of pair (i < j) in the current lists, or null when it is in neither.
Vec3* DemSystem::pair_shear(int i, int j) {
  if (static_cast<std::size_t>(i) + 1 < list_.row_start.size()) {
    const auto b = list_.partner.begin() + list_.row_start[i], e = list_.partner.begin() + list_.row_start[i + 1];
    const auto at = std::lower_bound(b, e, j);
    if (at != e && *at == j) return &shear_[at - list_.partner.begin()];
  }
  const NeighbourList& L = lattice_.rows;
  if (static_cast<std::size_t>(j) + 1 < L.row_start.size()) {
    const auto b = L.partner.begin() + L.row_start[j], e = L.partner.begin() + L.row_start[j + 1];
    const auto at = std::lower_bound(b, e, i);
    if (at != e && *at == i) return &lattice_.shear[at - L.partner.begin()];
  }
  return nullptr;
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
  for_each_pair([&](int i, int j, const LinearContactCoeffs& c, const Vec3&) {
    const Vec3 d = p_.position[i] - p_.position[j];
    const double len = d.norm();
    if (len > 0.0) links.push_back({i, j, d / len, c.kn, c.kt});
  });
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
  std::vector<double> extra;  // the force contributors' stiffness per particle
  if (contributors_ && contributors_->any_stiffness()) {
    extra.assign(n, 0.0);
    contributors_->add_stiffness(p_, extra);
  }
  return dem::critical_time_step(p_, links, extra);
}

double DemSystem::critical_time_step() {
  if (!list_valid_) build_list_from(p_.position);
  return dt_critical_;
}

}  // namespace flexmem::dem
