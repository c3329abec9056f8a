// Bad input is rejected with a message naming the value; blow-ups name particle and step.
#include <catch2/catch.hpp>
#include <limits>

#include "tests/support/dem_engine_fixtures.hpp"
#include "core/error.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;
using Catch::Matchers::Contains;

TEST_CASE("invalid contact, material, bond and particle parameters are rejected", "[dem][input]") {
  DemSystem sys;
  const int m = sys.add_material({2500.0, 1.0, 0.0});
  LinearContactParams p = elastic_law(1e5, 1e4, 0.3);
  p.normal_stiffness = -1.0;
  CHECK_THROWS_WITH(sys.set_contact(m, m, p), Contains("normal_stiffness = -1"));
  p = elastic_law(std::numeric_limits<double>::quiet_NaN());
  CHECK_THROWS_WITH(sys.set_contact(m, m, p), Contains("normal_stiffness = nan"));
  p = elastic_law(1e5, 1e4, -0.1);
  CHECK_THROWS_WITH(sys.set_contact(m, m, p), Contains("friction = -0.1"));
  p = elastic_law(1e5);
  p.normal_damping_ratio = 1.0;
  CHECK_THROWS_WITH(sys.set_contact(m, m, p), Contains("normal_damping_ratio = 1 ") && Contains("[0, 1)"));
  p.normal_damping_ratio = 0.0;
  p.shear_damping_ratio = -0.2;
  CHECK_THROWS_WITH(sys.set_contact(m, m, p), Contains("shear_damping_ratio = -0.2"));
  CHECK_THROWS_WITH(sys.add_material({0.0, 1.0, 0.0}), Contains("density = 0"));
  CHECK_THROWS_WITH(sys.add_material({2500.0, 1.0, 1.5}), Contains("local_damping = 1.5"));
  CHECK_THROWS_WITH(sys.add_particle({0, 0, 0}, -1e-3, m), Contains("radius = -0.001"));
  CHECK_THROWS_WITH(sys.add_particle({0, 0, 0}, std::numeric_limits<double>::infinity(), m), Contains("radius = inf"));
  // density so small the mass underflows to zero
  const int tiny = sys.add_material({1e-320, 1.0, 0.0});
  CHECK_THROWS_WITH(sys.add_particle({0, 0, 0}, 1e-3, tiny), Contains("mass = 0"));
  BondParams b;
  b.normal_stiffness = 0.0;
  CHECK_THROWS_WITH(sys.add_bond_params(b), Contains("normal_stiffness = 0"));
  PlaneWall w;
  w.normal = {0, 0, 2};
  CHECK_THROWS_WITH(sys.add_plane_wall(w), Contains("normal"));
}

TEST_CASE("a time step above the critical estimate is rejected, naming both", "[dem][input]") {
  DemSystem sys = make_system(elastic_law(1e5));
  sys.add_particle({0, 0, 0}, 1e-3, 0);
  sys.add_particle({1.99e-3, 0, 0}, 1e-3, 0);
  const double dtc = sys.critical_time_step();
  REQUIRE(std::isfinite(dtc));
  CHECK_THROWS_WITH(sys.step(1.5 * dtc), Contains("time step dt = ") && Contains("critical estimate"));
  CHECK_THROWS_WITH(sys.step(-1.0), Contains("dt = -1"));
  CHECK_NOTHROW(sys.step(0.9 * dtc));
}

TEST_CASE("a blow-up stops with the particle and the step", "[dem][input]") {
  DemSystem sys = make_system(elastic_law(1e5));
  sys.add_particle({0, 0, 0}, 1e-3, 0);
  sys.add_particle({5e-3, 0, 0}, 1e-3, 0);
  sys.step(1e-6);
  sys.particles().external_force[1] = {std::numeric_limits<double>::infinity(), 0, 0};
  // velocity becomes infinite in step 2, the position in step 3, where the run stops
  CHECK_THROWS_WITH(sys.run(10, 1e-6), Contains("particle 1") && Contains("step 3"));
  CHECK(sys.step_count() == 2);
}
