#pragma once
// Small builders shared by the DEM engine tests.
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "dem/system.hpp"

namespace flexmem::dem::testing {

inline double sphere_mass(double r, double rho) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * rho; }

// Bitwise equality of two position (or velocity) lists: restarts must reproduce every bit.
inline bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// One material (density rho) and one contact law for all pairs (and walls of material 0).
inline DemSystem make_system(const LinearContactParams& law, double rho = 2500.0, DemConfig cfg = {}) {
  DemSystem sys(cfg);
  const int m = sys.add_material({rho, 1.0, 0.0});
  sys.set_contact(m, m, law);
  return sys;
}

inline LinearContactParams elastic_law(double kn, double kt = 0.0, double mu = 0.0) {
  LinearContactParams p;
  p.normal_stiffness = kn;
  p.shear_stiffness = kt;
  p.friction = mu;
  return p;
}

}  // namespace flexmem::dem::testing
