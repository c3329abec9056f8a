// The thread count changes nothing, bitwise: spheres inside a bonded-ball membrane (pair
// contacts, membrane contacts, bonds, walls, gravity, damping, energy book-keeping) stepped
// on one and on two threads. Each particle sums its forces in the same fixed order whatever
// the split of the work, so every bit must agree.
#include <catch2/catch.hpp>
#include <omp.h>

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

// A run whose thread count changes between steps (as run.threads = 0 does while it times the
// counts, triaxial/thread_count.hpp) follows the one-thread run bit for bit: nothing kept from a
// step (split of the work, per-thread scratch, deferred particles) may depend on the last count.
TEST_CASE("spheres in a bonded membrane: changing the thread count between steps changes no bit", "[dem][determinism]") {
  const int before = omp_get_max_threads();
  MembraneSpecimen one = make_membrane_specimen(1, 2e-4), any = make_membrane_specimen(0, 2e-4);
  const double dt = 0.3 * one.sys.critical_time_step();
  for (int s = 0; s < 150; ++s) {
    omp_set_num_threads(s % 7 < 3 ? 2 : 1);  // runs of 3 steps on two threads, 4 on one
    REQUIRE(any.sys.threads() == (s % 7 < 3 ? 2 : 1));
    one.sys.step(dt);
    any.sys.step(dt);
  }
  omp_set_num_threads(before);
  const Particles &a = one.sys.particles(), &b = any.sys.particles();
  CHECK(same_bits(a.position, b.position));
  CHECK(same_bits(a.velocity, b.velocity));
  CHECK(same_bits(a.angular_velocity, b.angular_velocity));
  CHECK(same_bits(a.force, b.force));
  CHECK(one.sys.energy().dissipated_viscous == any.sys.energy().dissipated_viscous);
}
