#include "dem/contact_linear.hpp"

#include "core/validate_value.hpp"

namespace flexmem::dem {

void validate(const LinearContactParams& p, const std::string& what) {
  require_positive(what, "normal_stiffness", p.normal_stiffness, "N/m");
  require_non_negative(what, "shear_stiffness", p.shear_stiffness, "N/m");
  require_non_negative(what, "friction", p.friction, "");
  require_ratio(what, "normal_damping_ratio", p.normal_damping_ratio);
  require_ratio(what, "shear_damping_ratio", p.shear_damping_ratio);
  require_non_negative(what, "normal_damping_rate", p.normal_damping_rate, "1/s");
  require_non_negative(what, "shear_damping_rate", p.shear_damping_rate, "1/s");
}

namespace {

// The update flag is a template parameter: a runtime bool in the loop blocks vectorization.
template <bool Update, bool ShearDamping, bool Energy>
[[gnu::always_inline]] inline void batch_loop(LinearContactBatch& b, double dt) {
  const int m = b.size;
#pragma omp simd
  for (int k = 0; k < m; ++k) {
    const double dist = std::sqrt(b.rsq[k]);
    const double inv = 1.0 / dist;
    b.nx[k] = b.dx[k] * inv, b.ny[k] = b.dy[k] * inv, b.nz[k] = b.dz[k] * inv;
    linear_contact_lane<ShearDamping, Energy>(b.kn[k], b.kt[k], b.mu[k], b.cn[k], b.ct[k], b.nx[k], b.ny[k],
                        b.nz[k], b.radsum[k] - dist, b.dvx[k], b.dvy[k], b.dvz[k], b.spx[k],
                        b.spy[k], b.spz[k], dt, Update, b.sx[k], b.sy[k], b.sz[k], b.fx[k],
                        b.fy[k], b.fz[k], b.ax[k], b.ay[k], b.az[k], b.fn[k], b.dvisc[k], b.dfric[k], b.slid[k]);
  }
}

}  // namespace

// Cloned for AVX2 where the CPU has it; -ffp-contract=off keeps every clone's rounding identical.
__attribute__((target_clones("avx2", "default")))
void linear_contact_batch(LinearContactBatch& b, double dt, bool update_shear, bool energy) {
  const int variant = (update_shear ? 4 : 0) + (b.shear_damping ? 2 : 0) + (energy ? 1 : 0);
  switch (variant) {
    case 0: batch_loop<false, false, false>(b, dt); break;
    case 1: batch_loop<false, false, true>(b, dt); break;
    case 2: batch_loop<false, true, false>(b, dt); break;
    case 3: batch_loop<false, true, true>(b, dt); break;
    case 4: batch_loop<true, false, false>(b, dt); break;
    case 5: batch_loop<true, false, true>(b, dt); break;
    case 6: batch_loop<true, true, false>(b, dt); break;
    default: batch_loop<true, true, true>(b, dt); break;
  }
}

}  // namespace flexmem::dem
