// The particle-membrane contact law on a batch: each lane is the same arithmetic as one call of
// the scalar law (dem/contact_linear.hpp) with the dashpot coefficients of that contact's
// effective mass, so the batch changes no bit of a run.
#include <catch2/catch.hpp>

#include <cmath>

#include "coupling/membrane_contact_batch.hpp"

using namespace flexmem;

TEST_CASE("membrane contact batch: every lane equals the scalar law, bit for bit", "[coupling][contact]") {
  // 29 contacts (not a multiple of any vector width: the loop's tail runs too), spread-out inputs,
  // some sliding (large shear against a small normal force), one with a massless contact point.
  for (const dem::DampingForm form : {dem::DampingForm::critical_ratio, dem::DampingForm::mass_proportional}) {
    dem::LinearContactParams law;
    law.normal_stiffness = 2.0e6;
    law.shear_stiffness = 1.0e6;
    law.friction = 0.3;
    law.damping = form;
    law.normal_damping_ratio = 0.2;
    law.shear_damping_ratio = 0.1;
    law.normal_damping_rate = 500.0;
    law.shear_damping_rate = 250.0;
    coupling::MembraneContactBatch batch;
    batch.size = 29;
    auto value = [](int k, int c) { return std::sin(1.3 * k + 0.7 * c + 0.2) * (1.0 + 0.1 * c); };
    for (int k = 0; k < batch.size; ++k) {
      batch.particle_mass[k] = 2.0e-4 * (1.5 + value(k, 0));
      batch.surface_mass[k] = k == 5 ? 0.0 : 1.0e-5 * (1.5 + value(k, 1));
      Eigen::Vector3d n(value(k, 2), value(k, 3), value(k, 4) + 0.1);
      n /= n.norm();
      batch.nx[k] = n.x(), batch.ny[k] = n.y(), batch.nz[k] = n.z();
      batch.overlap[k] = 1.0e-5 * (1.1 + value(k, 5));
      batch.dvx[k] = 0.01 * value(k, 6), batch.dvy[k] = 0.01 * value(k, 7), batch.dvz[k] = 0.01 * value(k, 8);
      batch.spx[k] = 0.01 * value(k, 9), batch.spy[k] = 0.01 * value(k, 10), batch.spz[k] = 0.01 * value(k, 11);
      const double scale = k % 3 == 0 ? 1.0e-4 : 1.0e-7;  // every third lane at the Coulomb cap
      batch.sx[k] = scale * value(k, 12), batch.sy[k] = scale * value(k, 13), batch.sz[k] = scale * value(k, 14);
    }
    const coupling::MembraneContactBatch in = batch;
    const double dt = 1.3e-6;
    coupling::membrane_contact_batch(batch, law, dt);
    int slid = 0;
    for (int k = 0; k < batch.size; ++k) {
      const double meff = in.surface_mass[k] > 0.0 ? dem::effective_mass(in.particle_mass[k], in.surface_mass[k])
                                                   : in.particle_mass[k];
      const dem::LinearContactCoeffs c{law.normal_stiffness, law.shear_stiffness, law.friction,
                                       dem::normal_damping_coefficient(law, meff),
                                       dem::shear_damping_coefficient(law, meff)};
      Eigen::Vector3d shear(in.sx[k], in.sy[k], in.sz[k]);
      const dem::LinearContactForce f =
          dem::linear_contact(c, Eigen::Vector3d(in.nx[k], in.ny[k], in.nz[k]), in.overlap[k],
                              Eigen::Vector3d(in.dvx[k], in.dvy[k], in.dvz[k]),
                              Eigen::Vector3d(in.spx[k], in.spy[k], in.spz[k]), dt, true, shear);
      CHECK(batch.cn[k] == c.cn);
      CHECK(batch.ct[k] == c.ct);
      CHECK(batch.fx[k] == f.force[0]);
      CHECK(batch.fy[k] == f.force[1]);
      CHECK(batch.fz[k] == f.force[2]);
      CHECK(batch.ax[k] == f.torque_arm[0]);
      CHECK(batch.ay[k] == f.torque_arm[1]);
      CHECK(batch.az[k] == f.torque_arm[2]);
      CHECK(batch.fn[k] == f.normal_force);
      CHECK(batch.slid[k] == f.slid);
      CHECK(batch.sx[k] == shear[0]);
      CHECK(batch.sy[k] == shear[1]);
      CHECK(batch.sz[k] == shear[2]);
      slid += f.slid != 0.0;
    }
    CHECK(slid > 0);                // both branches of the Coulomb cap are exercised
    CHECK(slid < batch.size);
  }
}
