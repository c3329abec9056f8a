// The coupled FEM membrane gives the same bits on one and on two threads: spheres pressed
// into an SVK membrane (element forces and sphere-triangle contacts both threaded), with the
// contact dashpots at the half step and implicit, without and with plate bending.
#include <catch2/catch.hpp>

#include <cstring>

#include "coupling/coupled_membrane_system.hpp"
#include "tests/support/membrane_specimen.hpp"

using namespace flexmem;
using Eigen::Vector3d;

namespace {

bool same_bits(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vector3d)) == 0;
}

struct Coupled {
  dem::testing::MembraneSpecimen spheres;
  meshes::SurfaceMesh mesh;
  fem::ExplicitMembrane membrane;
  coupling::MembraneContacts contacts;
  coupling::CoupledMembraneSystem system;

  static meshes::SurfaceMesh inner_surface(const meshes::HexCylinder& hex) {
    meshes::SurfaceMesh m = hex.mesh;  // on the balls' inner surface: the outer spheres overlap it
    const double shrink = (hex.radius - hex.ball_radius) / hex.radius;
    for (auto& x : m.nodes) x.head<2>() *= shrink;
    return m;
  }
  static fem::ExplicitMembraneParams latex(int threads, bool bending) {
    fem::ExplicitMembraneParams p;
    p.material = {1.25e6, 0.2, 3e-4};
    p.local_damping = 0.05;
    p.threads = threads;
    p.bending = bending;
    return p;
  }
  static coupling::MembraneContactParams law(int threads) {
    coupling::MembraneContactParams c;
    c.law.normal_stiffness = 2e3;
    c.law.shear_stiffness = 1e3;
    c.law.friction = 0.5;
    c.law.normal_damping_ratio = 0.3;
    c.surface_offset = 1.5e-4;
    c.skin = 2e-4;
    c.threads = threads;
    return c;
  }
  Coupled(int threads, bool bending)
      : spheres(dem::testing::make_membrane_specimen(threads, 0.0, false, 3, false)),
        mesh(inner_surface(spheres.hex)),
        membrane(mesh, latex(threads, bending)),
        contacts(mesh, law(threads), 1.0e-3),
        system(spheres.sys, membrane, contacts) {
    for (const char* ring : {"bottom_ring", "top_ring"})
      for (int k : mesh.node_sets.at(ring)) membrane.prescribe_velocity(k, Vector3d::Zero());
  }
};

}  // namespace

TEST_CASE("coupled FEM membrane: 1 and 2 threads give the same bits", "[coupling][determinism]") {
  const bool implicit = GENERATE(false, true);  // dashpots at the half step, and in the implicit sweep
  const bool bending = GENERATE(false, true);   // one thread scatters the element forces, two gather them
  INFO("implicit dashpots: " << implicit << ", bending: " << bending);
  Coupled one(1, bending), two(2, bending);
  one.spheres.sys.set_implicit_dashpots(implicit);
  two.spheres.sys.set_implicit_dashpots(implicit);
  REQUIRE(two.membrane.triangles().size() > 2048);  // above the serial threshold of the element loop
  const double dt = 0.3 * one.system.critical_time_step();
  one.system.step(dt);
  two.system.step(dt);
  REQUIRE(two.contacts.stats().contacts > 200);  // the outer spheres press into the membrane
  for (int s = 0; s < 120; ++s) {
    one.system.step(dt);
    two.system.step(dt);
  }
  CHECK(one.contacts.stats().contacts == two.contacts.stats().contacts);
  CHECK(one.contacts.stats().normal_force_sum == two.contacts.stats().normal_force_sum);
  CHECK(same_bits(one.spheres.sys.particles().position, two.spheres.sys.particles().position));
  CHECK(same_bits(one.spheres.sys.particles().angular_velocity, two.spheres.sys.particles().angular_velocity));
  CHECK(same_bits(one.membrane.positions(), two.membrane.positions()));
  CHECK(same_bits(one.membrane.velocities(), two.membrane.velocities()));
  CHECK(one.system.membrane_strain_energy() == two.system.membrane_strain_energy());
  if (bending) CHECK(same_bits(one.membrane.spins(), two.membrane.spins()));
}
