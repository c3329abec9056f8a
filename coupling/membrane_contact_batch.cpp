#include "coupling/membrane_contact_batch.hpp"

namespace flexmem::coupling {

namespace {

template <dem::DampingForm Form>
[[gnu::always_inline]] inline void batch_loop(MembraneContactBatch& b, const dem::LinearContactParams& law, double dt) {
  const int m = b.size;
  const double kn = law.normal_stiffness, kt = law.shear_stiffness, mu = law.friction;
  dem::LinearContactParams p = law;
  p.damping = Form;  // a constant in the loop: no branch on the form per lane
  double dvisc = 0.0, dfric = 0.0;  // unused: Energy = false
#pragma omp simd
  for (int k = 0; k < m; ++k) {
    const double mi = b.particle_mass[k], ms = b.surface_mass[k];
    const double combined = dem::effective_mass(mi, ms);
    const double meff = ms > 0.0 ? combined : mi;
    b.cn[k] = dem::normal_damping_coefficient(p, meff);
    b.ct[k] = dem::shear_damping_coefficient(p, meff);
    dem::linear_contact_lane<true, false>(kn, kt, mu, b.cn[k], b.ct[k], b.nx[k], b.ny[k], b.nz[k], b.overlap[k],
                                          b.dvx[k], b.dvy[k], b.dvz[k], b.spx[k], b.spy[k], b.spz[k], dt, true,
                                          b.sx[k], b.sy[k], b.sz[k], b.fx[k], b.fy[k], b.fz[k], b.ax[k], b.ay[k],
                                          b.az[k], b.fn[k], dvisc, dfric, b.slid[k]);
  }
}

}  // namespace

// Cloned for AVX2 where the CPU has it; no FMA in either clone, so both round alike.
__attribute__((target_clones("avx2", "default")))
void membrane_contact_batch(MembraneContactBatch& b, const dem::LinearContactParams& law, double dt) {
  if (law.damping == dem::DampingForm::critical_ratio)
    batch_loop<dem::DampingForm::critical_ratio>(b, law, dt);
  else
    batch_loop<dem::DampingForm::mass_proportional>(b, law, dt);
}

}  // namespace flexmem::coupling
