// The bonded-ball membrane relaxed dynamically by the DEM engine (mesh edges as linear
// contact bonds, Eq. 25) converges to the static CHOLMOD solution of the same bond network
// (verification/load_cases, an independent linear solver with ball rotations).
#include <catch2/catch.hpp>

#include <cmath>

#include "verification/load_cases.hpp"
#include "dem/membrane_stiffness.hpp"
#include "dem/system.hpp"
#include "meshes/hex_cylinder.hpp"

using namespace flexmem;

TEST_CASE("bonded-ball membrane: dynamic relaxation equals the static CHOLMOD elongation", "[coupling][ball]") {
  verification::VerificationCase c;
  c.load = verification::VerificationLoad::tension;
  c.model = verification::MembraneModel::ball;
  c.cylinder.height = 0.05;
  c.cylinder.ratio = 20.0;
  c.youngs = 1.4e6;
  c.poisson = 0.3;
  // Axial strain 1e-4: the bond network's geometric nonlinearity stays ~1e-4 of the answer.
  c.force = 1e-4 * c.youngs * 2.0 * M_PI * c.cylinder.radius * c.thickness;
  const verification::VerificationResult reference = verification::run_verification(c);

  const meshes::HexCylinder hex = meshes::make_hex_cylinder(c.cylinder);
  REQUIRE(hex.mesh.nodes.size() == reference.mesh.nodes.size());
  dem::DemSystem sys;
  const int m = sys.add_material({1000.0, 1.0, 0.7});  // heavy local damping: dynamic relaxation
  dem::LinearContactParams law;
  law.normal_stiffness = 1e3;
  sys.set_contact(m, m, law);
  for (const auto& x : hex.mesh.nodes) sys.add_particle(x, hex.ball_radius, m);
  dem::BondParams bond;
  bond.normal_stiffness = dem::normal_stiffness(c.youngs, c.poisson, c.thickness);  // Eq. 25
  bond.shear_stiffness = dem::shear_stiffness(c.youngs, c.poisson, c.thickness);    // Eq. 25
  std::vector<std::array<int, 2>> edges;
  for (const meshes::Edge& e : meshes::unique_edges(hex.mesh)) edges.push_back(e.nodes);
  sys.add_bonds(edges, sys.add_bond_params(bond));
  const auto& bottom = hex.mesh.node_sets.at("bottom_ring");
  const auto& top = hex.mesh.node_sets.at("top_ring");
  for (int i : bottom) sys.particles().fixity[i] = dem::fix_z;  // held axially, radially free
  for (int i : top) sys.particles().external_force[i] = {0, 0, c.force / top.size()};
  auto elongation = [&] {
    double dz = 0.0;
    for (int i : top) dz += (sys.particles().position[i] - hex.mesh.nodes[i]).z();
    return dz / top.size();
  };
  const double dt = 0.5 * sys.critical_time_step();
  double previous = 0.0;
  for (int k = 0; k < 400; ++k) {
    sys.run(250, dt);
    const double now = elongation();
    if (k > 20 && std::abs(now - previous) < 1e-8 * std::abs(now)) break;
    previous = now;
  }
  INFO("dynamic " << elongation() << " m, static " << reference.numeric << " m");
  CHECK(elongation() == Approx(reference.numeric).epsilon(1e-3));
}
