// Bonded pair: normal mode sqrt(2 Kn / m), shear modes sqrt(7 Ks / m) (free spin) and
// sqrt(2 Ks / m) (rotation fixed); tension carried, strengths break the bond.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

// Period from the zero crossings (upward) of a signal sampled every step.
double measured_period(DemSystem& sys, double dt, int steps, const std::function<double(const DemSystem&)>& signal) {
  double last = signal(sys), first_cross = -1.0, last_cross = -1.0;
  int crossings = 0;
  for (int s = 0; s < steps; ++s) {
    sys.step(dt);
    const double now = signal(sys);
    if (last < 0.0 && now >= 0.0) {
      const double t = sys.time() - dt * now / (now - last);  // linear interpolation
      if (first_cross < 0.0) first_cross = t; else ++crossings;
      last_cross = t;
    }
    last = now;
  }
  REQUIRE(crossings >= 3);
  return (last_cross - first_cross) / crossings;
}

struct Pair {
  DemSystem sys;
  double m;
};

Pair bonded_pair(double kn, double ks, const Eigen::Vector3d& v_rel) {
  const double r = 1e-3;
  DemSystem sys = make_system(elastic_law(1e5));
  sys.add_particle({0, 0, 0}, r, 0, 0.5 * v_rel);
  sys.add_particle({-2 * r, 0, 0}, r, 0, -0.5 * v_rel);  // i = 0 at +x of j = 1
  BondParams bp;
  bp.normal_stiffness = kn;
  bp.shear_stiffness = ks;
  const std::array<std::array<int, 2>, 1> e{{{0, 1}}};
  sys.add_bonds(e, sys.add_bond_params(bp));
  return {std::move(sys), sphere_mass(r, 2500.0)};
}

}  // namespace

TEST_CASE("bonded pair: normal oscillation at sqrt(2 Kn / m)", "[dem][bond]") {
  const double kn = 2e4;
  Pair p = bonded_pair(kn, 0.0, {1e-3, 0, 0});
  const double w = std::sqrt(2.0 * kn / p.m);
  const double dt = 2e-3 / w;
  const double T = measured_period(p.sys, dt, static_cast<int>(5 * 2 * M_PI / w / dt),
                                   [](const DemSystem& s) { return s.particles().velocity[0].x(); });
  CHECK(T == Approx(2 * M_PI / w).epsilon(1e-4));
  // the bond carries tension: the pair never separates beyond the amplitude v/(2w) * 2
  const double L = (p.sys.particles().position[0] - p.sys.particles().position[1]).norm();
  CHECK(std::abs(L - 2e-3) <= 1e-3 / w * 1.001);
}

TEST_CASE("bonded pair: shear modes sqrt(7 Ks / m) with spin and sqrt(2 Ks / m) without", "[dem][bond]") {
  const double ks = 1e4;
  {
    // du/dt = dv_t - r (w_i + w_j); Fs = -Ks us on i; I w' = r Ks us on both:
    // us'' = -2 Ks us (1/m + r^2/I) = -7 Ks us / m for solid spheres (I = 0.4 m r^2).
    Pair p = bonded_pair(1e5, ks, {0, 1e-3, 0});
    const double w = std::sqrt(7.0 * ks / p.m);
    const double dt = 2e-3 / w;
    const double T = measured_period(p.sys, dt, static_cast<int>(5 * 2 * M_PI / w / dt),
                                     [](const DemSystem& s) { return s.bonds()[0].shear.y(); });
    CHECK(T == Approx(2 * M_PI / w).epsilon(2e-4));
  }
  {
    Pair p = bonded_pair(1e5, ks, {0, 1e-3, 0});
    for (int i = 0; i < 2; ++i) p.sys.particles().fixity[i] = fix_rotation;  // prescribed spin 0
    const double w = std::sqrt(2.0 * ks / p.m);
    const double dt = 2e-3 / w;
    const double T = measured_period(p.sys, dt, static_cast<int>(5 * 2 * M_PI / w / dt),
                                     [](const DemSystem& s) { return s.bonds()[0].shear.y(); });
    CHECK(T == Approx(2 * M_PI / w).epsilon(2e-4));
    CHECK(p.sys.particles().angular_velocity[0].norm() == 0.0);
  }
}

TEST_CASE("bond strength: a bond pulled beyond its normal strength breaks and carries nothing", "[dem][bond]") {
  const double r = 1e-3, kn = 1e4;
  DemSystem sys = make_system(elastic_law(1e5));
  sys.add_particle({0, 0, 0}, r, 0, {0.05, 0, 0});
  sys.add_particle({-2 * r, 0, 0}, r, 0, {-0.05, 0, 0});
  BondParams bp;
  bp.normal_stiffness = kn;
  bp.normal_strength = kn * 1e-6;  // breaks at 1 um extension (the free amplitude is 2.3 um)
  const std::array<std::array<int, 2>, 1> e{{{0, 1}}};
  sys.add_bonds(e, sys.add_bond_params(bp));
  const double dt = 1e-6;
  double max_tension = 0.0;
  while (!sys.bonds()[0].broken && sys.time() < 1e-2) {
    sys.step(dt);
    if (!sys.bonds()[0].broken) max_tension = std::max(max_tension, sys.bond_views()[0].normal_force);
  }
  REQUIRE(sys.bonds()[0].broken);
  CHECK(max_tension <= bp.normal_strength);
  CHECK(max_tension > 0.9 * bp.normal_strength);
  const double v = sys.particles().velocity[0].x();
  sys.run(100, dt);
  CHECK(sys.particles().velocity[0].x() == v);  // free flight
}

TEST_CASE("bond batch: every lane equals the scalar law, bit for bit", "[dem][bond]") {
  // 37 bonds (not a multiple of any vector width: the loop's tail runs too) with spread-out inputs,
  // damping on, shear updated; each lane against bond_force of contact_bond.hpp.
  BondBatch batch;
  batch.size = 37;
  std::vector<Eigen::Vector3d> shear(batch.size);
  auto value = [](int k, int c) { return std::sin(1.7 * k + 0.9 * c + 0.3) * (1.0 + 0.1 * c); };
  for (int m = 0; m < batch.size; ++m) {
    batch.bond[m] = m;
    batch.dx[m] = 2e-3 * value(m, 0);
    batch.dy[m] = 2e-3 * value(m, 1);
    batch.dz[m] = 2e-3 * value(m, 2) + 1e-4;
    batch.dvx[m] = value(m, 3);
    batch.dvy[m] = value(m, 4);
    batch.dvz[m] = value(m, 5);
    batch.spx[m] = 1e-3 * value(m, 6);
    batch.spy[m] = 1e-3 * value(m, 7);
    batch.spz[m] = 1e-3 * value(m, 8);
    batch.rest[m] = 2e-3 * (1.0 + 0.05 * value(m, 9));
    batch.kn[m] = 270.6 * (1.0 + 0.5 * value(m, 10));
    batch.ks[m] = 90.2 * (1.0 + 0.5 * value(m, 11));
    batch.cn[m] = 0.01 * (1.0 + value(m, 12));
    batch.cs[m] = 0.005 * (1.0 + value(m, 13));
    shear[m] = 1e-5 * Eigen::Vector3d(value(m, 14), value(m, 15), value(m, 16));
    batch.sx[m] = shear[m].x();
    batch.sy[m] = shear[m].y();
    batch.sz[m] = shear[m].z();
  }
  const double dt = 1e-6;
  bond_batch(batch, dt, true, true);
  for (int m = 0; m < batch.size; ++m) {
    const Eigen::Vector3d d(batch.dx[m], batch.dy[m], batch.dz[m]);
    const double length = std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
    const Eigen::Vector3d n(d.x() / length, d.y() / length, d.z() / length);
    const BondForce f = bond_force(batch.kn[m], batch.ks[m], batch.cn[m], batch.cs[m], batch.rest[m], n, length,
                                   Eigen::Vector3d(batch.dvx[m], batch.dvy[m], batch.dvz[m]),
                                   Eigen::Vector3d(batch.spx[m], batch.spy[m], batch.spz[m]), dt, true, shear[m]);
    CHECK(batch.fx[m] == f.force.x());
    CHECK(batch.fy[m] == f.force.y());
    CHECK(batch.fz[m] == f.force.z());
    CHECK(batch.ax[m] == f.torque_arm.x());
    CHECK(batch.ay[m] == f.torque_arm.y());
    CHECK(batch.az[m] == f.torque_arm.z());
    CHECK(batch.tension[m] == f.normal_force);
    CHECK(batch.dissipated[m] == f.dissipated_viscous);
    CHECK(batch.sx[m] == shear[m].x());
    CHECK(batch.sy[m] == shear[m].y());
    CHECK(batch.sz[m] == shear[m].z());
  }
}
