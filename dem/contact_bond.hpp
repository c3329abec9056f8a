#pragma once
// Linear contact bond (paper §3.3.1): normal and shear springs that carry tension,
// no friction, no moment. Bonds come from an explicit edge list (e.g. mesh edges).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

namespace flexmem::dem {

struct BondParams {
  double normal_stiffness = 0.0;  // N/m, Kn > 0 (Eq. 25 for the membrane)
  double shear_stiffness = 0.0;   // N/m, Ks >= 0 (Eq. 25)
  double normal_strength = std::numeric_limits<double>::infinity();  // N, tensile force that breaks it (> 0)
  double shear_strength = std::numeric_limits<double>::infinity();   // N, shear force that breaks it (> 0)
  double normal_damping_ratio = 0.0;  // -, [0, 1), c = 2 beta sqrt(meff Kn)
  double shear_damping_ratio = 0.0;   // -, [0, 1)
};

// Throws flexmem::Error naming the field, value, range and unit.
void validate(const BondParams& p, const std::string& what);

struct Bond {
  int i = 0, j = 0;            // particle ids
  int params = 0;              // index into DemSystem bond params
  double rest_length = 0.0;    // m, distance at creation
  Eigen::Vector3d shear = Eigen::Vector3d::Zero();  // m, accumulated shear displacement (of i relative to j)
  bool broken = false;         // set when a strength is exceeded; a broken bond carries nothing
};

struct BondForce {
  Eigen::Vector3d force;       // N, on i (j receives -force)
  Eigen::Vector3d torque_arm;  // n x Fs at the bond mid-point: torque_i -= r_i arm, torque_j -= r_j arm
  double normal_force;         // N, tension > 0
  double shear_force;          // N, |Fs|
  double dissipated_viscous;   // J over this step
};

// n: unit vector from j to i; length = |x_i - x_j|; dv = v_i - v_j; spin = r_i w_i + r_j w_j.
// Normal force Fn = Kn (length - L0) pulls i towards j when stretched (tension positive).
inline BondForce bond_force(double kn, double ks, double cn, double cs, double rest_length,
                            const Eigen::Vector3d& n, double length, const Eigen::Vector3d& dv,
                            const Eigen::Vector3d& spin, double dt, bool update_shear,
                            Eigen::Vector3d& shear) {
  BondForce out;
  const double vn = dv.dot(n);
  const Eigen::Vector3d vt = dv - vn * n - spin.cross(n);
  const double tension = kn * (length - rest_length) + cn * vn;
  if (update_shear) {
    shear += vt * dt;
    shear -= shear.dot(n) * n;
  }
  const Eigen::Vector3d fs = -(ks * shear + cs * vt);
  out.force = -tension * n + fs;
  out.torque_arm = n.cross(fs);
  out.normal_force = tension;
  out.shear_force = fs.norm();
  out.dissipated_viscous = (cn * vn * vn + cs * vt.squaredNorm()) * dt;
  return out;
}

}  // namespace flexmem::dem
