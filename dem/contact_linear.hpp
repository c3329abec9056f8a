#pragma once
// Linear spring-dashpot contact with Coulomb friction and incremental shear history
// (the Cundall-Strack / LAMMPS gran/hooke/history law), as small pure functions.
#include <Eigen/Core>
#include <Eigen/Geometry>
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

// Plain arrays (not Eigen) so the hot loop stays scalar (no store-forwarding stalls).
struct LinearContactForce {
  double force[3];             // N, on i (j receives -force)
  double torque_arm[3];        // n x Ft: torque_i -= r_i * arm, torque_j -= r_j * arm
  double normal_force;         // N, kn delta - cn vn (compression > 0)
  double dissipated_viscous;   // J, dashpot work over this step (energy book-keeping)
  double dissipated_friction;  // J, shear-spring energy released by sliding this step
  double slid;                 // 1 when the Coulomb cap bound the shear force, else 0
};

// The law on scalars, branch-free (selects only) so that linear_contact_batch vectorizes and
// every caller (pair batch, walls, measurements) rounds exactly alike.
// In: unit normal n (j to i), overlap, relative velocity dv = v_i - v_j, spin = r_i w_i + r_j w_j.
// In/out: shear s. Out: force f on i, torque arm a = n x Ft, normal force fn, dissipation, slid = 1
// when the Coulomb cap bound the shear force (else 0).
// ShearDamping = false drops the ct terms (all ct == 0): same values, fewer operations.
// Energy = false skips the dissipation outputs (left unset).
template <bool ShearDamping = true, bool Energy = true>
[[gnu::always_inline]] inline void linear_contact_lane(
    double kn, double kt, double mu, double cn, double ct, double nx, double ny, double nz,
    double overlap, double dvx, double dvy, double dvz, double spx, double spy, double spz,
    double dt, bool update_shear, double& sx, double& sy, double& sz, double& fx, double& fy,
    double& fz, double& ax, double& ay, double& az, double& fn, double& dvisc, double& dfric, double& slid) {
  const double vn = dvx * nx + dvy * ny + dvz * nz;
  // relative tangential velocity at the contact point: dv - vn n - spin x n
  const double tx = dvx - vn * nx - (spy * nz - spz * ny);
  const double ty = dvy - vn * ny - (spz * nx - spx * nz);
  const double tz = dvz - vn * nz - (spx * ny - spy * nx);
  fn = kn * overlap - cn * vn;
  double hx = sx, hy = sy, hz = sz;
  if (update_shear) {
    hx += tx * dt;
    hy += ty * dt;
    hz += tz * dt;
    const double hn = hx * nx + hy * ny + hz * nz;  // keep the spring in the tangent plane
    hx -= hn * nx;
    hy -= hn * ny;
    hz -= hn * nz;
  }
  double gx, gy, gz;
  if constexpr (ShearDamping) {
    gx = -(kt * hx + ct * tx), gy = -(kt * hy + ct * ty), gz = -(kt * hz + ct * tz);
  } else {
    gx = -(kt * hx), gy = -(kt * hy), gz = -(kt * hz);
  }
  const double ft2 = gx * gx + gy * gy + gz * gz;
  const double cap = mu * std::abs(fn);
  const bool slide = ft2 > cap * cap;  // Coulomb: |Ft| <= mu |Fn|
  slid = slide ? 1.0 : 0.0;
  const double ratio = slide ? cap / std::sqrt(ft2) : 1.0;
  // sliding: the spring keeps what the cap allows
  double px, py, pz;
  if constexpr (ShearDamping) {
    const double d = kt > 0.0 ? ct / kt : 0.0;
    px = ratio * (hx + d * tx) - d * tx, py = ratio * (hy + d * ty) - d * ty, pz = ratio * (hz + d * tz) - d * tz;
  } else {
    px = ratio * hx, py = ratio * hy, pz = ratio * hz;
  }
  if constexpr (Energy) {
    const double e_trial = 0.5 * kt * (hx * hx + hy * hy + hz * hz);
    const double e_slid = 0.5 * kt * (px * px + py * py + pz * pz);
    dfric = slide ? e_trial - e_slid : 0.0;
  }
  sx = slide ? px : hx;
  sy = slide ? py : hy;
  sz = slide ? pz : hz;
  gx = slide ? gx * ratio : gx;
  gy = slide ? gy * ratio : gy;
  gz = slide ? gz * ratio : gz;
  fx = fn * nx + gx;
  fy = fn * ny + gy;
  fz = fn * nz + gz;
  ax = ny * gz - nz * gy;
  ay = nz * gx - nx * gz;
  az = nx * gy - ny * gx;
  if constexpr (Energy) {
    if constexpr (ShearDamping)
      dvisc = (cn * vn * vn + ct * (tx * tx + ty * ty + tz * tz)) * dt;
    else
      dvisc = cn * vn * vn * dt;
  }
}

// One contact evaluation. n: unit normal from j to i; overlap = radius_sum - distance (> 0);
// dv = v_i - v_j; spin = r_i w_i + r_j w_j (for a wall: r_i w_i).
// shear (m) is the accumulated tangential displacement, updated in place when update_shear
// (and rescaled when sliding, as in LAMMPS gran/hooke/history).
[[gnu::always_inline]] inline LinearContactForce linear_contact(
    const LinearContactCoeffs& c, const Eigen::Vector3d& n, double overlap,
    const Eigen::Vector3d& dv, const Eigen::Vector3d& spin, double dt, bool update_shear,
    Eigen::Vector3d& shear) {
  LinearContactForce o;
  linear_contact_lane(c.kn, c.kt, c.mu, c.cn, c.ct, n[0], n[1], n[2], overlap, dv[0], dv[1], dv[2],
                      spin[0], spin[1], spin[2], dt, update_shear, shear[0], shear[1], shear[2],
                      o.force[0], o.force[1], o.force[2], o.torque_arm[0], o.torque_arm[1],
                      o.torque_arm[2], o.normal_force, o.dissipated_viscous, o.dissipated_friction, o.slid);
  return o;
}

// A batch of particle-particle contacts as structure-of-arrays, evaluated in one vectorized
// loop. Inputs: branch d = x_i - x_j with rsq = |d|^2 and the radius sum; outputs as above.
struct LinearContactBatch {
  static constexpr int capacity = 64;
  int size = 0;
  bool shear_damping = false;  // some ct != 0 in the batch
  int pair[capacity], i[capacity], j[capacity];
  double dx[capacity], dy[capacity], dz[capacity], rsq[capacity], radsum[capacity];
  double dvx[capacity], dvy[capacity], dvz[capacity], spx[capacity], spy[capacity], spz[capacity];
  double kn[capacity], kt[capacity], mu[capacity], cn[capacity], ct[capacity];
  double sx[capacity], sy[capacity], sz[capacity];
  double fx[capacity], fy[capacity], fz[capacity], ax[capacity], ay[capacity], az[capacity];
  double fn[capacity], dvisc[capacity], dfric[capacity];
  double nx[capacity], ny[capacity], nz[capacity], slid[capacity];  // unit normal (j to i); 1 = at the Coulomb cap

  // Adds touching pair q (particles i, j; d = x_i - x_j, relative velocity dv = v_i - v_j, sum of
  // the contact-point spins r_i w_i + r_j w_j, stored shear displacement s); true when full.
  bool append(int q, int pi, int pj, double ddx, double ddy, double ddz, double drsq, double dradsum, double dv0,
              double dv1, double dv2, double sp0, double sp1, double sp2, const LinearContactCoeffs& c,
              const Eigen::Vector3d& s) {
    const int k = size++;
    pair[k] = q;
    i[k] = pi;
    j[k] = pj;
    dx[k] = ddx;
    dy[k] = ddy;
    dz[k] = ddz;
    rsq[k] = drsq;
    radsum[k] = dradsum;
    dvx[k] = dv0;
    dvy[k] = dv1;
    dvz[k] = dv2;
    spx[k] = sp0;
    spy[k] = sp1;
    spz[k] = sp2;
    kn[k] = c.kn;
    kt[k] = c.kt;
    mu[k] = c.mu;
    cn[k] = c.cn;
    ct[k] = c.ct;
    shear_damping = shear_damping || c.ct != 0.0;
    sx[k] = s[0];
    sy[k] = s[1];
    sz[k] = s[2];
    return size == capacity;
  }
};

// Evaluates batch.size contacts: n = d / sqrt(rsq), overlap = radsum - sqrt(rsq).
// energy = false leaves dvisc and dfric unset.
void linear_contact_batch(LinearContactBatch& batch, double dt, bool update_shear, bool energy = true);

}  // namespace flexmem::dem
