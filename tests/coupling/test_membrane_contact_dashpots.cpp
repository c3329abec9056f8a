// The FEM membrane's contact dashpots in the implicit correction (DemConfig::implicit_dashpots):
// a sphere on a held membrane against the end-of-step dashpot written out by hand, and the exact
// momentum exchange with a free membrane. Thread independence: test_coupled_thread_count.cpp;
// the stability onset: tests/triaxial/test_time_step_stability.cpp.
#include <catch2/catch.hpp>

#include <cmath>

#include "coupling/coupled_membrane_system.hpp"
#include "tests/support/flat_meshes.hpp"

using namespace flexmem;
using Eigen::Vector3d;

namespace {

constexpr double spacing = 1e-3, rho = 1000.0, thickness = 3e-4, kn = 200.0, beta = 0.5;

fem::ExplicitMembraneParams latex() {
  fem::ExplicitMembraneParams p;
  p.material = {1.25e6, 0.2, thickness};
  p.density = rho;
  return p;
}

coupling::MembraneContactParams frictionless_law() {
  coupling::MembraneContactParams c;
  c.law.normal_stiffness = kn;
  c.law.shear_stiffness = 100.0;
  c.law.friction = 0.0;
  c.law.normal_damping_ratio = beta;
  c.surface_offset = 0.0;
  c.skin = 2e-4;
  return c;
}

dem::DemSystem one_sphere(const Vector3d& position, double radius, const Vector3d& velocity, bool implicit) {
  dem::DemConfig config;
  config.gravity = Vector3d::Zero();
  config.threads = 1;
  config.implicit_dashpots = implicit;
  dem::DemSystem system(config);
  const int m = system.add_material(dem::Material{});
  system.add_particle(position, radius, m, velocity);
  return system;
}

}  // namespace

TEST_CASE("membrane contact dashpots: a sphere on a held membrane follows the dashpot read at the end-of-step velocity",
          "[coupling][membrane][dashpots]") {
  // Every node held (velocity 0): the sphere is the only free body, so the Jacobi sweep is exact.
  // It sits over an interior vertex (x = 4 a, y = row 4) and moves along z only: one normal
  // contact, normal +z, overlap d = r - z. The vertex's lumped mass is rho t (6 triangles of
  // sqrt(3)/4 a^2) / 3 = rho t sqrt(3)/2 a^2, m_eff = m m_k / (m + m_k), c = 2 beta sqrt(m_eff kn).
  // After the first half kick v' and the drift to z, the second half kick must solve
  //   v+ = v' + h (kn d - c v+) / m,  i.e.  v+ = (v' + h kn d / m) / (1 + h c / m)   (h = dt / 2).
  const auto mesh = testing::flat_lattice(9, 9, spacing);
  fem::ExplicitMembrane membrane(mesh, latex());
  for (int k = 0; k < static_cast<int>(mesh.nodes.size()); ++k) membrane.prescribe_velocity(k, Vector3d::Zero());
  const double r = 1e-3, row = 4 * spacing * std::sqrt(3.0) / 2.0;
  dem::DemSystem dem = one_sphere(Vector3d(4 * spacing, row, r - 2e-6), r, Vector3d(0, 0, -0.05), true);
  coupling::MembraneContacts contacts(mesh, frictionless_law(), r);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  const dem::Particles& p = dem.particles();
  const double m = p.mass[0], mk = rho * thickness * std::sqrt(3.0) / 2.0 * spacing * spacing;
  REQUIRE(membrane.masses()[4 * 9 + 4] == Approx(mk).epsilon(1e-12));
  const double c = 2.0 * beta * std::sqrt(m * mk / (m + mk) * kn);
  const double dt = 0.9 * coupled.critical_time_step(), h = 0.5 * dt;
  coupled.step(dt);  // the first step evaluates the initial forces
  REQUIRE(contacts.stats().contacts == 1);
  const double f_tol = 1e-10 * kn * 2e-6, v_tol = h * f_tol / m;
  for (int s = 0; s < 5; ++s) {
    const double v_half = p.velocity[0].z() + h * p.force[0].z() / m;
    const double z = p.position[0].z() + dt * v_half, d = r - z;
    REQUIRE(d > 0.0);
    const double expected = (v_half + h * kn * d / m) / (1.0 + h * c / m);
    coupled.step(dt);
    REQUIRE(contacts.stats().contacts == 1);
    CHECK(p.velocity[0].z() == Approx(expected).margin(v_tol));
    CHECK(p.force[0].z() == Approx(kn * d - c * expected).margin(f_tol));
    // The node takes the reaction of the corrected force: the same contact seen from the membrane.
    CHECK(coupled.contact_reactions()[4 * 9 + 4].z() == Approx(-(kn * d - c * expected)).margin(f_tol));
    CHECK(std::abs(p.velocity[0].x()) + std::abs(p.velocity[0].y()) < 1e-12);
  }
}

TEST_CASE("membrane contact dashpots: the implicit correction keeps the momentum of sphere and free membrane",
          "[coupling][membrane][dashpots]") {
  // No node held, no gravity: contact forces are internal, so the total momentum must not change
  // (the correction adds -C dv to the sphere and, by the barycentric weights, the opposite to the nodes).
  const auto mesh = testing::flat_lattice(9, 9, spacing);
  fem::ExplicitMembrane membrane(mesh, latex());
  const double r = 1e-3;
  dem::DemSystem dem = one_sphere(Vector3d(4.3e-3, 3.1e-3, r + 1e-5), r, Vector3d(0.01, 0.004, -0.2), true);
  coupling::MembraneContactParams law = frictionless_law();
  law.law.friction = 0.5;  // sticking contacts: shear dashpots in the sweep too
  law.law.shear_damping_ratio = beta;
  auto momentum = [&] {
    Vector3d total = dem.particles().mass[0] * dem.particles().velocity[0];
    for (std::size_t k = 0; k < membrane.masses().size(); ++k) total += membrane.masses()[k] * membrane.velocities()[k];
    return total;
  };
  const Vector3d before = momentum();
  coupling::MembraneContacts contacts(mesh, law, r);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  const double dt = 0.6 * coupled.critical_time_step();
  int touched = 0;
  for (int step = 0; step < 3000; ++step) {
    coupled.step(dt);
    touched += contacts.stats().contacts > 0;
  }
  CHECK(touched > 10);
  CHECK((momentum() - before).norm() < 1e-12 * before.norm());
}
