// Implicit dashpots (DemConfig::implicit_dashpots): the one-dof case against the end-of-step
// dashpot written out by hand, momentum conservation of the correction, and thread independence.
// The stability onsets are in tests/triaxial/test_time_step_stability.cpp.
#include <catch2/catch.hpp>

#include <cmath>

#include "tests/support/dem_engine_fixtures.hpp"
#include "tests/support/membrane_specimen.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

constexpr double overlap0 = 1e-5;  // m, at each wall at the start

// A sphere pressed between two plane walls (z = 0 up, z = top down), normal springs and dashpots
// only (kt = 0), moving along z: one dof.
DemSystem sphere_between_walls(bool implicit, double beta, double v0) {
  LinearContactParams law = elastic_law(2e6);
  law.normal_damping_ratio = beta;
  DemConfig config;
  config.implicit_dashpots = implicit;
  DemSystem sys = make_system(law, 920.0, config);
  const double r = 3e-3;
  sys.add_particle({0, 0, r - overlap0}, r, 0, {0, 0, v0});
  PlaneWall w;
  w.normal = Vec3::UnitZ();
  sys.add_plane_wall(w);
  w.normal = -Vec3::UnitZ();
  w.point = Vec3(0, 0, 2 * (r - overlap0));
  sys.add_plane_wall(w);
  return sys;
}

}  // namespace

TEST_CASE("implicit dashpots: one dof follows the dashpots read at the end-of-step velocity", "[dem][dashpots]") {
  // One body with normal links only: M + h C is diagonal and the Jacobi sweep exact. After the first
  // half kick v' and the drift to z, with overlaps d0 = r - z (bottom wall), d1 = z + r - top, the
  // second half kick must solve  v+ = v' + h (kn (d0 - d1) - 2 c v+) / m  (h = dt / 2), i.e.
  //   v+ = (v' + h kn (d0 - d1) / m) / (1 + 2 h c / m),  c = 2 beta sqrt(m kn)  (m_eff = m for a wall),
  // the force kept for the next step is kn (d0 - d1) - 2 c v+, and the walls carry kn d0 - c v+ and kn d1 + c v+.
  const double beta = 0.5, v0 = 1e-4;
  DemSystem sys = sphere_between_walls(true, beta, v0);
  sys.compute_forces();
  const Particles& p = sys.particles();
  const double m = p.mass[0], kn = 2e6, c = 2 * beta * std::sqrt(m * kn), r = p.radius[0];
  const double top = sys.plane_wall(1).point.z();
  const double dt = 0.8 * sys.critical_time_step(), h = 0.5 * dt;
  // The spring forces are differences of two ~kn overlap0 terms: compare to round-off of those.
  const double f_tol = 1e-12 * kn * overlap0, v_tol = h * f_tol / m;
  for (int s = 0; s < 5; ++s) {
    const double v_half = p.velocity[0].z() + h * p.force[0].z() / m;
    const double z = p.position[0].z() + dt * v_half;
    const double d0 = r - z, d1 = z + r - top;
    REQUIRE(d0 > 0.0);
    REQUIRE(d1 > 0.0);
    const double expected = (v_half + h * kn * (d0 - d1) / m) / (1.0 + 2.0 * h * c / m);
    sys.step(dt);
    CHECK(p.velocity[0].z() == Approx(expected).margin(v_tol));
    CHECK(p.force[0].z() == Approx(kn * (d0 - d1) - 2.0 * c * expected).margin(f_tol));
    CHECK(sys.plane_wall_load(0).normal_force == Approx(kn * d0 - c * expected).margin(f_tol));
    CHECK(sys.plane_wall_load(1).normal_force == Approx(kn * d1 + c * expected).margin(f_tol));
  }
  // Dashpots at the half-step velocity instead: v+ = v' + h (kn (d0 - d1) - 2 c v') / m.
  DemSystem half = sphere_between_walls(false, beta, v0);
  half.compute_forces();
  const Particles& q = half.particles();
  const double v_half = q.velocity[0].z() + h * q.force[0].z() / m;
  const double z = q.position[0].z() + dt * v_half;
  const double d0 = r - z, d1 = z + r - top;
  half.step(dt);
  CHECK(q.velocity[0].z() == Approx(v_half + h * (kn * (d0 - d1) - 2.0 * c * v_half) / m).margin(v_tol));
}

TEST_CASE("implicit dashpots: the correction keeps the linear momentum of a free damped packing", "[dem][dashpots]") {
  // The correction adds equal and opposite forces at each contact: no walls, no gravity, so the
  // total linear momentum stays at its start to round-off, while the motion differs from the
  // same packing with dashpots at the half-step velocity (the correction acted).
  auto packing = [](bool implicit) {
    LinearContactParams law = elastic_law(2e6, 1e6, 0.3);
    law.normal_damping_ratio = law.shear_damping_ratio = 0.5;
    DemConfig config;
    config.implicit_dashpots = implicit;
    DemSystem sys = make_system(law, 920.0, config);
    const double r = 3e-3, s = 2 * r - 4e-6;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          const double a = std::sin(1.3 * i + 2.1 * j + 0.7 * k);
          sys.add_particle({i * s, j * s, k * s}, r, 0, Vec3(0.02 * a, -0.01 * a, 0.015 * std::cos(3.0 * i + k)),
                           Vec3(5.0 * a, 2.0, -3.0 * a));
        }
    return sys;
  };
  DemSystem sys = packing(true), twin = packing(false);
  const Vec3 p0 = sys.linear_momentum();
  const double dt = 0.3 * sys.critical_time_step();  // stable for both
  int touching = 0;
  for (int s = 0; s < 200; ++s) {
    sys.step(dt);
    twin.step(dt);
    touching += sys.pair_contact_count() > 0;
  }
  REQUIRE(touching > 0);
  CHECK((sys.linear_momentum() - p0).norm() <= 1e-12 * 27 * sys.particles().mass[0] * 0.02);
  CHECK((sys.particles().velocity[13] - twin.particles().velocity[13]).norm() > 1e-6);
}

TEST_CASE("implicit dashpots: 1 and 2 threads give the same bits", "[dem][dashpots][determinism]") {
  MembraneSpecimen one = make_membrane_specimen(1, 2e-4), two = make_membrane_specimen(2, 2e-4);
  REQUIRE(two.sys.particles().size() > 2048);  // above the serial threshold
  one.sys.set_implicit_dashpots(true);
  two.sys.set_implicit_dashpots(true);
  const double dt = 0.6 * one.sys.critical_time_step();
  for (int s = 0; s < 150; ++s) {
    one.sys.step(dt);
    two.sys.step(dt);
  }
  const Particles &a = one.sys.particles(), &b = two.sys.particles();
  CHECK(same_bits(a.position, b.position));
  CHECK(same_bits(a.velocity, b.velocity));
  CHECK(same_bits(a.angular_velocity, b.angular_velocity));
  CHECK(same_bits(a.force, b.force));
  CHECK(one.sys.plane_wall_load(1).normal_force == two.sys.plane_wall_load(1).normal_force);
}
