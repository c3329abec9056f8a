#include "dem/contact_bond.hpp"

#include "core/validate_value.hpp"

namespace flexmem::dem {

void validate(const BondParams& p, const std::string& what) {
  require_positive(what, "normal_stiffness", p.normal_stiffness, "N/m");
  require_non_negative(what, "shear_stiffness", p.shear_stiffness, "N/m");
  if (std::isnan(p.normal_strength) || !(p.normal_strength > 0.0))
    reject(what, "normal_strength", p.normal_strength, "N", "> 0 (infinity: unbreakable)");
  if (std::isnan(p.shear_strength) || !(p.shear_strength > 0.0))
    reject(what, "shear_strength", p.shear_strength, "N", "> 0 (infinity: unbreakable)");
  require_ratio(what, "normal_damping_ratio", p.normal_damping_ratio);
  require_ratio(what, "shear_damping_ratio", p.shear_damping_ratio);
}

namespace {

// The update and energy flags are template parameters: a runtime bool in the loop blocks
// vectorization. Every line is the scalar law of bond_force (contact_bond.hpp) on one lane.
template <bool Update, bool Energy>
[[gnu::always_inline]] inline void bond_loop(BondBatch& b, double dt) {
  const int m = b.size;
#pragma omp simd
  for (int k = 0; k < m; ++k) {
    const double len = std::sqrt(b.dx[k] * b.dx[k] + b.dy[k] * b.dy[k] + b.dz[k] * b.dz[k]);
    const double nx = b.dx[k] / len, ny = b.dy[k] / len, nz = b.dz[k] / len;
    const double dvx = b.dvx[k], dvy = b.dvy[k], dvz = b.dvz[k];
    const double spx = b.spx[k], spy = b.spy[k], spz = b.spz[k];
    const double vn = dvx * nx + dvy * ny + dvz * nz;
    const double vtx = dvx - vn * nx - (spy * nz - spz * ny);
    const double vty = dvy - vn * ny - (spz * nx - spx * nz);
    const double vtz = dvz - vn * nz - (spx * ny - spy * nx);
    const double tension = b.kn[k] * (len - b.rest[k]) + b.cn[k] * vn;
    double sx = b.sx[k], sy = b.sy[k], sz = b.sz[k];
    if constexpr (Update) {
      sx += vtx * dt;
      sy += vty * dt;
      sz += vtz * dt;
      const double sn = sx * nx + sy * ny + sz * nz;
      sx -= sn * nx;
      sy -= sn * ny;
      sz -= sn * nz;
      b.sx[k] = sx;
      b.sy[k] = sy;
      b.sz[k] = sz;
    }
    const double ks = b.ks[k], cs = b.cs[k];
    const double fsx = -(ks * sx + cs * vtx), fsy = -(ks * sy + cs * vty), fsz = -(ks * sz + cs * vtz);
    b.fx[k] = -tension * nx + fsx;
    b.fy[k] = -tension * ny + fsy;
    b.fz[k] = -tension * nz + fsz;
    b.ax[k] = ny * fsz - nz * fsy;
    b.ay[k] = nz * fsx - nx * fsz;
    b.az[k] = nx * fsy - ny * fsx;
    b.fsx[k] = fsx;
    b.fsy[k] = fsy;
    b.fsz[k] = fsz;
    b.tension[k] = tension;
    if constexpr (Energy) b.dissipated[k] = (b.cn[k] * vn * vn + cs * (vtx * vtx + vty * vty + vtz * vtz)) * dt;
  }
}

}  // namespace

// Cloned for AVX2 where the CPU has it; -ffp-contract=off keeps every clone's rounding identical.
__attribute__((target_clones("avx2", "default")))
void bond_batch(BondBatch& b, double dt, bool update_shear, bool energy) {
  if (update_shear) {
    if (energy) bond_loop<true, true>(b, dt); else bond_loop<true, false>(b, dt);
  } else {
    if (energy) bond_loop<false, true>(b, dt); else bond_loop<false, false>(b, dt);
  }
}

}  // namespace flexmem::dem
