#include "dem/time_step.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace flexmem::dem {

double critical_time_step(const Particles& p, std::span<const SpringLink> links, std::span<const double> translational) {
  const int n = p.size();
  std::vector<Vec3> kt(n, Vec3::Zero()), kr(n, Vec3::Zero());  // diagonal stiffness per dof
  auto add = [&](int i, const SpringLink& l) {
    const Vec3 n2 = l.normal.cwiseProduct(l.normal);
    kt[i] += l.normal_stiffness * n2 + l.shear_stiffness * (Vec3::Ones() - n2);
    kr[i] += l.shear_stiffness * p.radius[i] * p.radius[i] * (Vec3::Ones() - n2);
  };
  for (const SpringLink& l : links) {
    add(l.i, l);
    if (l.j >= 0) add(l.j, l);
  }
  if (!translational.empty())
    for (int i = 0; i < n; ++i) kt[i] += Vec3::Constant(translational[i]);
  double dt = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      // Two equal masses on a spring k: omega^2 = 2 k / m, dt_crit = 2 / omega = sqrt(2 m / k).
      if (kt[i][d] > 0.0) dt = std::min(dt, std::sqrt(2.0 * p.mass[i] / kt[i][d]));
      if (kr[i][d] > 0.0) dt = std::min(dt, std::sqrt(2.0 * p.inertia[i] / kr[i][d]));
    }
  }
  return dt;
}

}  // namespace flexmem::dem
