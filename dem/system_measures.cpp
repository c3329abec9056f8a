// DemSystem measurements of the current state: contacts, bonds, energies, momenta.
#include "dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace flexmem::dem {

std::vector<ContactView> DemSystem::contacts() const {
  std::vector<ContactView> out;
  if (!list_valid_) return out;
  for_each_pair([&](int i, int j, const LinearContactCoeffs& coeffs, const Vec3& shear) {
    const Vec3 d = p_.position[i] - p_.position[j];
    const double radsum = p_.radius[i] + p_.radius[j];
    const double rsq = d.squaredNorm();
    if (rsq >= radsum * radsum) return;
    const double dist = std::sqrt(rsq);
    ContactView c;
    c.i = i;
    c.j = j;
    c.branch = d;
    c.normal = d / dist;
    c.overlap = radsum - dist;
    Vec3 sh = shear;
    const LinearContactForce f =
        linear_contact(coeffs, c.normal, c.overlap, p_.velocity[i] - p_.velocity[j],
                       p_.radius[i] * p_.angular_velocity[i] + p_.radius[j] * p_.angular_velocity[j],
                       0.0, false, sh);
    c.normal_force = f.normal_force;
    c.shear_force = Vec3(f.force[0], f.force[1], f.force[2]) - f.normal_force * c.normal;
    out.push_back(c);
  });
  // In (i, j) order, whichever list holds the pair: measurements sum them in that order.
  std::sort(out.begin(), out.end(), [](const ContactView& a, const ContactView& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  return out;
}

int DemSystem::pair_contact_count() const {
  if (!list_valid_) return 0;
  int count = 0;
  for_each_pair([&](int i, int j, const LinearContactCoeffs&, const Vec3&) {
    const double radsum = p_.radius[i] + p_.radius[j];
    if ((p_.position[i] - p_.position[j]).squaredNorm() < radsum * radsum) ++count;
  });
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
    for_each_pair([&](int i, int j, const LinearContactCoeffs& c, const Vec3& shear) {
      const double radsum = p_.radius[i] + p_.radius[j];
      const double dist = (p_.position[i] - p_.position[j]).norm();
      if (dist >= radsum) return;
      e.contact_spring += 0.5 * c.kn * (radsum - dist) * (radsum - dist) + 0.5 * c.kt * shear.squaredNorm();
    });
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

}  // namespace flexmem::dem
