// Critical time step: sqrt(2 m / k) for two equal masses on a spring (= 2 / omega_max),
// bonds included; runs just below it stay bounded, just above it grow.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

TEST_CASE("critical time step of a bonded pair is 2 / sqrt(2 Kn / m)", "[dem][time_step]") {
  const double r = 1e-3, kn = 3e4, m = sphere_mass(r, 2500.0);
  DemSystem sys = make_system(elastic_law(1e5));
  sys.add_particle({0, 0, 0}, r, 0);
  sys.add_particle({3e-3, 0, 0}, r, 0);  // apart: only the bond acts
  BondParams bp;
  bp.normal_stiffness = kn;
  const std::array<std::array<int, 2>, 1> e{{{0, 1}}};
  sys.add_bonds(e, sys.add_bond_params(bp));
  const double expected = 2.0 / std::sqrt(2.0 * kn / m);
  CHECK(sys.critical_time_step() == Approx(expected).epsilon(1e-12));
  // Central differences are stable below 2 / omega: the amplitude stays near v / omega.
  sys.particles().velocity[0] = {1e-3, 0, 0};
  double a = 0.0;
  for (int k = 0; k < 5000; ++k) {
    sys.step(0.98 * expected);
    a = std::max(a, std::abs((sys.particles().position[0] - sys.particles().position[1]).norm() - 3e-3));
  }
  const double exact = 1e-3 / std::sqrt(2.0 * kn / m);  // relative speed / omega
  CHECK(a > 0.5 * exact);
  CHECK(a < 10.0 * exact);  // bounded (near the limit the discrete amplitude is amplified)
  CHECK_THROWS(sys.step(1.02 * expected));  // above the estimate: rejected
}

TEST_CASE("critical time step of a cubic lattice: translation and rotation dofs", "[dem][time_step]") {
  // Interior sphere of a simple cubic lattice: per dof K = 2 kn + 4 kt (translation),
  // 4 kt r^2 (rotation) -> dt = min(sqrt(2 m / (2 kn + 4 kt)), sqrt(2 I / (4 kt r^2))).
  const double r = 1e-3, s = 1.99e-3, kn = 2e6, kt = 1e6;
  DemSystem sys = make_system(elastic_law(kn, kt, 0.5));
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) sys.add_particle({i * s, j * s, k * s}, r, 0);
  const double m = sphere_mass(r, 2500.0), I = 0.4 * m * r * r;
  const double expected = std::min(std::sqrt(2 * m / (2 * kn + 4 * kt)), std::sqrt(2 * I / (4 * kt * r * r)));
  CHECK(sys.critical_time_step() == Approx(expected).epsilon(1e-12));
}
