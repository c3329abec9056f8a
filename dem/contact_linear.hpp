#pragma once
// Linear spring-dashpot contact with Coulomb friction and incremental shear history
// (the Cundall-Strack / LAMMPS gran/hooke/history law), as small pure functions.
#include <Eigen/Core>
#include <cmath>
#include <string>

namespace flexmem::dem {

// How the viscous dashpot coefficients are given.
enum class DampingForm {
  critical_ratio,     // c = 2 beta sqrt(meff k)  (beta = *_damping_ratio, in [0, 1))
  mass_proportional,  // c = gamma meff            (gamma = *_damping_rate, 1/s; LAMMPS gran/hooke)
};

struct LinearContactParams {
  double normal_stiffness = 0.0;      // N/m, kn > 0
  double shear_stiffness = 0.0;       // N/m, kt >= 0
  double friction = 0.0;              // -, mu >= 0 (Coulomb cap |Ft| <= mu |Fn|)
  DampingForm damping = DampingForm::critical_ratio;
  double normal_damping_ratio = 0.0;  // -, [0, 1)
  double shear_damping_ratio = 0.0;   // -, [0, 1)
  double normal_damping_rate = 0.0;   // 1/s, >= 0 (mass_proportional only)
  double shear_damping_rate = 0.0;    // 1/s, >= 0 (mass_proportional only)
};

// Throws flexmem::Error naming the field, value, range and unit; `what` names the pair.
void validate(const LinearContactParams& p, const std::string& what);

// Dashpot coefficients (N s/m) for a contact of effective mass meff (kg).
inline double normal_damping_coefficient(const LinearContactParams& p, double meff) {
  return p.damping == DampingForm::critical_ratio
             ? 2.0 * p.normal_damping_ratio * std::sqrt(meff * p.normal_stiffness)
             : p.normal_damping_rate * meff;
}
inline double shear_damping_coefficient(const LinearContactParams& p, double meff) {
  return p.damping == DampingForm::critical_ratio
             ? 2.0 * p.shear_damping_ratio * std::sqrt(meff * p.shear_stiffness)
             : p.shear_damping_rate * meff;
}
inline double effective_mass(double mi, double mj) { return mi * mj / (mi + mj); }

// Coefficients of one contact, resolved once per neighbour-list entry.
struct LinearContactCoeffs {
  double kn, kt, mu, cn, ct;
};

struct LinearContactForce {
  Eigen::Vector3d force;       // N, on i (j receives -force)
  Eigen::Vector3d torque_arm;  // n x Ft: torque_i -= r_i * arm, torque_j -= r_j * arm
  double normal_force;         // N, kn delta - cn vn (compression > 0)
  double dissipated_viscous;   // J, dashpot work over this step (energy book-keeping)
  double dissipated_friction;  // J, shear-spring energy released by sliding this step
};

// One contact evaluation. n: unit normal from j to i; overlap = radius_sum - distance (> 0);
// dv = v_i - v_j; spin = r_i w_i + r_j w_j (for a wall: r_i w_i).
// shear (m) is the accumulated tangential displacement, updated in place when update_shear.
inline LinearContactForce linear_contact(const LinearContactCoeffs& c, const Eigen::Vector3d& n,
                                         double overlap, const Eigen::Vector3d& dv,
                                         const Eigen::Vector3d& spin, double dt,
                                         bool update_shear, Eigen::Vector3d& shear) {
  LinearContactForce out;
  const double vn = dv.dot(n);
  const Eigen::Vector3d vt = dv - vn * n - spin.cross(n);  // relative tangential velocity at the contact point
  const double fn = c.kn * overlap - c.cn * vn;
  if (update_shear) {
    shear += vt * dt;
    shear -= shear.dot(n) * n;  // keep the spring in the tangent plane
  }
  Eigen::Vector3d ft = -(c.kt * shear + c.ct * vt);
  const double ft2 = ft.squaredNorm();
  const double cap = c.mu * std::abs(fn);
  out.dissipated_friction = 0.0;
  if (ft2 > cap * cap) {
    const double ratio = cap / std::sqrt(ft2);
    if (c.kt > 0.0) {
      const double e_trial = 0.5 * c.kt * shear.squaredNorm();
      const Eigen::Vector3d damp = (c.ct / c.kt) * vt;
      shear = ratio * (shear + damp) - damp;  // slide: spring carries what the cap allows
      out.dissipated_friction = e_trial - 0.5 * c.kt * shear.squaredNorm();
    }
    ft *= ratio;
  }
  out.force = fn * n + ft;
  out.torque_arm = n.cross(ft);
  out.normal_force = fn;
  out.dissipated_viscous = (c.cn * vn * vn + c.ct * vt.squaredNorm()) * dt;
  return out;
}

}  // namespace flexmem::dem
