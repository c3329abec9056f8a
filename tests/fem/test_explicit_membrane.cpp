// Explicit dynamic FEM membrane: relaxation to the analytical uniaxial answer, energy
// conservation without damping, detection of inverted elements.
#include <catch2/catch.hpp>

#include <cmath>

#include "fem/explicit_membrane.hpp"
#include "core/error.hpp"
#include "tests/support/flat_meshes.hpp"

using namespace flexmem::fem;
using Eigen::Vector3d;

namespace {

ExplicitMembraneParams latex(double damping_rate) {
  ExplicitMembraneParams p;
  p.material = {1.25e6, 0.2, 3e-4};
  p.density = 1000.0;
  p.damping_rate = damping_rate;
  return p;
}

}  // namespace

TEST_CASE("explicit membrane: damped relaxation of a strip in tension reaches F L / (E W t)", "[fem][explicit]") {
  const double L = 0.02, W = 0.01, F = 0.002;  // N: strain F / (E W t) = 5.3e-4
  const int nx = 10, ny = 5;
  const auto mesh = flexmem::testing::flat_rectangle(L, W, nx, ny);
  // Either damping must leave the static answer alone: viscous (mass-proportional) or Cundall local.
  const bool local = GENERATE(false, true);
  ExplicitMembraneParams params = latex(local ? 0.0 : 6000.0);
  if (local) params.local_damping = 0.3;
  ExplicitMembrane membrane(mesh, params);
  const Vector3d still = Vector3d::Zero();
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const int node = j * (nx + 1) + i;
      // x = 0 edge held along x (free to contract along y), one corner also along y;
      // z held everywhere: a flat membrane has no out-of-plane stiffness.
      membrane.prescribe_velocity(node, still, {i == 0, i == 0 && j == 0, true});
    }
  }
  const double dt = 0.5 * membrane.critical_time_step();
  for (int step = 0; step < 6000; ++step) {
    membrane.begin_step(dt);
    for (int j = 0; j <= ny; ++j) {  // uniform traction: edge nodes carry half a segment
      const double share = (j == 0 || j == ny) ? 0.5 / ny : 1.0 / ny;
      membrane.external_force()[j * (nx + 1) + nx] += Vector3d(F * share, 0.0, 0.0);
    }
    membrane.compute_forces();
    membrane.end_step(dt);
  }
  const double strain = F / (1.25e6 * W * 3e-4);
  // A uniform state is exact for constant-strain triangles; what remains is SVK's geometric
  // nonlinearity: nominal stress P11 = lambda S11 ~ E eps (1 + 3 eps / 2), i.e. 0.08 % here.
  for (int j = 0; j <= ny; ++j) {
    const double elongation = membrane.positions()[j * (nx + 1) + nx].x() - L;
    CHECK(elongation == Approx(strain * L * (1.0 - 1.5 * strain)).epsilon(2e-4));
  }
  const double contraction = membrane.positions()[ny * (nx + 1)].y() - W;  // node (0, W)
  CHECK(contraction == Approx(-0.2 * strain * W).epsilon(3e-3));
  CHECK(membrane.kinetic_energy() < 1e-12);
}

TEST_CASE("explicit membrane: total energy is conserved without damping", "[fem][explicit]") {
  const auto mesh = flexmem::testing::flat_rectangle(0.02, 0.02, 8, 8);
  ExplicitMembrane membrane(mesh, latex(0.0));
  // Boundary held; interior nodes get a smooth in-plane velocity field.
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i) {
      const int node = j * 9 + i;
      const bool boundary = i == 0 || j == 0 || i == 8 || j == 8;
      if (boundary) {
        membrane.prescribe_velocity(node, Vector3d::Zero());
      } else {
        membrane.prescribe_velocity(node, Vector3d::Zero(), {false, false, true});
        membrane.velocities()[node] = Vector3d(0.05 * std::sin(M_PI * i / 8) * std::sin(M_PI * j / 8), 0.0, 0.0);
      }
    }
  const double dt = 0.3 * membrane.critical_time_step();
  double strain_energy = membrane.compute_forces();
  const double initial = membrane.kinetic_energy() + strain_energy;
  double worst = 0.0;
  for (int step = 0; step < 4000; ++step) {
    membrane.begin_step(dt);
    strain_energy = membrane.compute_forces();
    membrane.end_step(dt);
    worst = std::max(worst, std::abs(membrane.kinetic_energy() + strain_energy - initial) / initial);
  }
  // Velocity Verlet: bounded O((omega dt)^2) energy oscillation, no drift; 1 % at dt = 0.3 dt_crit.
  CHECK(worst < 0.01);
}

TEST_CASE("explicit membrane: a collapsed element is reported with its id", "[fem][explicit]") {
  const auto mesh = flexmem::testing::flat_rectangle(0.01, 0.01, 2, 2);
  ExplicitMembrane membrane(mesh, latex(0.0));
  CHECK_NOTHROW(membrane.check_elements(0));
  CHECK(membrane.folded_elements() == 0);
  // The centre node moved onto the corner node 0: the triangles sharing both have zero area.
  membrane.positions()[4] = membrane.positions()[0];
  CHECK_THROWS_WITH(membrane.check_elements(17), Catch::Contains("element") && Catch::Contains("step 17"));
}

TEST_CASE("explicit membrane: folded elements are counted, a turned-over sheet is not an error", "[fem][explicit]") {
  const auto mesh = flexmem::testing::flat_rectangle(0.01, 0.01, 2, 2);
  ExplicitMembrane membrane(mesh, latex(0.0));
  // Rigid rotation by pi about the x axis: every normal reverses, nothing is strained.
  for (auto& x : membrane.positions()) x = Vector3d(x.x(), -x.y(), -x.z());
  CHECK_NOTHROW(membrane.check_elements(3));
  CHECK(membrane.folded_elements() == static_cast<int>(mesh.triangles.size()));
  CHECK(membrane.compute_forces() == Approx(0.0).margin(1e-20));  // no strain energy
}

TEST_CASE("explicit membrane: invalid parameters name the key", "[fem][explicit]") {
  const auto mesh = flexmem::testing::flat_rectangle(0.01, 0.01, 2, 2);
  ExplicitMembraneParams p = latex(0.0);
  p.mass_scaling = 0.5;
  CHECK_THROWS_WITH(ExplicitMembrane(mesh, p), Catch::Contains("mass_scaling"));
  p = latex(-1.0);
  CHECK_THROWS_WITH(ExplicitMembrane(mesh, p), Catch::Contains("damping_rate"));
  p = latex(0.0);
  p.material.poisson_ratio = 0.6;
  CHECK_THROWS_WITH(ExplicitMembrane(mesh, p), Catch::Contains("poisson"));
  p = latex(0.0);
  p.local_damping = 1.0;
  CHECK_THROWS_WITH(ExplicitMembrane(mesh, p), Catch::Contains("local_damping = 1") && Catch::Contains("[0, 1)"));
}
