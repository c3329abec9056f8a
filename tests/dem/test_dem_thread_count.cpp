// The thread count changes nothing, bitwise: spheres inside a bonded-ball membrane (pair
// contacts, membrane contacts, bonds, walls, gravity, damping, energy book-keeping) stepped
// on one and on two threads. Each particle sums its forces in the same fixed order whatever
// the split of the work, so every bit must agree.
#include <catch2/catch.hpp>

#include "tests/support/dem_engine_fixtures.hpp"
#include "tests/support/membrane_specimen.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

TEST_CASE("spheres in a bonded membrane: 1 and 2 threads give the same bits", "[dem][determinism]") {
  MembraneSpecimen one = make_membrane_specimen(1, 2e-4), two = make_membrane_specimen(2, 2e-4);
  REQUIRE(two.sys.threads() == 2);
  REQUIRE(two.sys.particles().size() > 2048);  // above the serial threshold: two threads share the work
  // The pair forces cross the split: spheres (first ids) touch membrane balls (last ids).
  auto sphere_ball = [&] {
    int count = 0;
    for (const ContactView& c : two.sys.contacts()) count += c.i < two.particles && c.j >= two.particles;
    return count;
  };
  two.sys.compute_forces();
  REQUIRE(sphere_ball() > 200);
  const double dt = 0.3 * one.sys.critical_time_step();
  for (int s = 0; s < 150; ++s) {
    one.sys.step(dt);
    two.sys.step(dt);
  }
  REQUIRE(sphere_ball() > 0);
  REQUIRE(one.sys.wall_contact_count() > 0);
  const Particles &a = one.sys.particles(), &b = two.sys.particles();
  CHECK(same_bits(a.position, b.position));
  CHECK(same_bits(a.velocity, b.velocity));
  CHECK(same_bits(a.angular_velocity, b.angular_velocity));
  CHECK(same_bits(a.force, b.force));
  const EnergyBook ea = one.sys.energy(), eb = two.sys.energy();
  CHECK(ea.dissipated_viscous == eb.dissipated_viscous);
  CHECK(ea.dissipated_friction == eb.dissipated_friction);
  CHECK(ea.dissipated_local == eb.dissipated_local);
  CHECK(one.sys.plane_wall_load(1).normal_force == two.sys.plane_wall_load(1).normal_force);
}
