// DemSystem checkpoint: the full state out (get_state) and back in (put_state).
#include "dem/system.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace flexmem::dem {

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
    for_each_pair([&](int i, int j, const LinearContactCoeffs&, const Vec3& shear) {
      const double radsum = p_.radius[i] + p_.radius[j];
      const bool touching = (p_.position[i] - p_.position[j]).squaredNorm() < radsum * radsum;
      if (touching || !shear.isZero(0.0)) s.contacts.push_back({i, j, shear});
    });
    std::sort(s.contacts.begin(), s.contacts.end(), [](const ContactHistory& a, const ContactHistory& b) {
      return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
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
  lattice_ = LatticePairs{};
  list_valid_ = false;
  if (!s.neighbour_reference.empty()) {
    if (static_cast<int>(s.neighbour_reference.size()) != n)
      throw Error("put_state: neighbour_reference has the wrong size");
    skin_ = s.skin;
    build_list_from(s.neighbour_reference);
    // History by (i, j), from whichever list holds the pair.
    for (const ContactHistory& c : s.contacts)
      if (Vec3* at = pair_shear(c.i, c.j)) *at = c.shear;
  }
  forces_current_ = s.forces_current && list_valid_;
}

}  // namespace flexmem::dem
