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

// A batch of bonds as structure-of-arrays, evaluated in one vectorized loop with the rounding of
// the scalar law above, term for term: inputs d = x_i - x_j, dv, spin and the bond's constants;
// the shear displacement (sx, sy, sz) is read and, with update_shear, written back; outputs the
// force on i (f), the torque arm n x Fs (a), Fs itself and the tension; with energy the viscous
// dissipation over dt (left unset otherwise).
struct BondBatch {
  static constexpr int capacity = 64;
  int size = 0;
  int bond[capacity];
  int i[capacity], j[capacity];        // the bond's particles (filled by the caller, not read by bond_batch)
  double ri[capacity], rj[capacity];   // m, their radii (likewise)
  double dx[capacity], dy[capacity], dz[capacity], dvx[capacity], dvy[capacity], dvz[capacity];
  double spx[capacity], spy[capacity], spz[capacity];
  double rest[capacity], kn[capacity], ks[capacity], cn[capacity], cs[capacity];
  double sx[capacity], sy[capacity], sz[capacity];
  double fx[capacity], fy[capacity], fz[capacity], ax[capacity], ay[capacity], az[capacity];
  double fsx[capacity], fsy[capacity], fsz[capacity], tension[capacity], dissipated[capacity];
};

void bond_batch(BondBatch& batch, double dt, bool update_shear, bool energy);

}  // namespace flexmem::dem
