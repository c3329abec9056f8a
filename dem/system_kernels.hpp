#pragma once
// Inline pieces shared by the DemSystem sources (system_*.cpp): the fixed reduction blocks,
// the velocity kick, and local damping + second half kick (fused into the force sweep when
// nothing else adds forces, run by step otherwise).
#include <cmath>
#include <cstdint>

#include "dem/system.hpp"

namespace flexmem::dem {

inline constexpr int kBlock = 512;  // fixed reduction blocks: sums do not depend on the thread count
inline int block_count(int n) { return (n + kBlock - 1) / kBlock; }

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

}  // namespace flexmem::dem
