// Bonded-ball cylinder membrane (mesh edges as bonds, Eq. 25 stiffnesses) under axial
// tension, relaxed dynamically with local damping: elongation vs dl = F H / (E A), A = 2 pi R t.
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/membrane_stiffness.hpp"
#include "dem/system.hpp"
#include "meshes/hex_cylinder.hpp"

using namespace flexmem;
using namespace flexmem::dem;

TEST_CASE("bonded-ball membrane under axial tension matches F H / (E A)", "[dem][membrane]") {
  meshes::CylinderSpec spec;
  spec.radius = 0.025;
  spec.height = 0.05;
  spec.ratio = 20.0;
  const meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  const double E = 1.4e6, nu = 0.3, t = 3e-4;
  BondParams bp;
  bp.normal_stiffness = normal_stiffness(E, nu, t);  // Eq. 25
  bp.shear_stiffness = shear_stiffness(E, nu, t);    // Eq. 25
  DemSystem sys;
  const int m = sys.add_material({1000.0, 1.0, 0.7});  // heavy local damping: dynamic relaxation
  LinearContactParams law;
  law.normal_stiffness = 1e3;
  sys.set_contact(m, m, law);
  for (const auto& x : hex.mesh.nodes) sys.add_particle(x, hex.ball_radius, m);
  std::vector<std::array<int, 2>> edges;
  for (const meshes::Edge& e : meshes::unique_edges(hex.mesh)) edges.push_back(e.nodes);
  sys.add_bonds(edges, sys.add_bond_params(bp));
  const auto& bottom = hex.mesh.node_sets.at("bottom_ring");
  const auto& top = hex.mesh.node_sets.at("top_ring");
  for (int i : bottom) sys.particles().fixity[i] = fix_z;
  const double strain = 1e-3;
  const double F = strain * E * 2.0 * M_PI * hex.radius * t;  // total axial force, N
  for (int i : top) sys.particles().external_force[i] = {0, 0, F / top.size()};
  const double dt = 0.5 * sys.critical_time_step();
  auto elongation = [&] {
    double z = 0.0;
    for (int i : top) z += sys.particles().position[i].z();
    return z / top.size() - hex.height;
  };
  double previous = 0.0;
  for (int k = 0; k < 200; ++k) {
    sys.run(250, dt);
    const double now = elongation();
    if (k > 20 && std::abs(now - previous) < 1e-7 * std::abs(now)) break;
    previous = now;
  }
  const double expected = F * hex.height / (E * 2.0 * M_PI * hex.radius * t);  // dl = F H / (E A)
  INFO("elongation " << elongation() << " m vs F H / (E A) = " << expected << " m, "
                     << sys.bonds().size() << " bonds, " << sys.particles().size() << " balls");
  CHECK(elongation() == Approx(expected).epsilon(5e-3));  // measured -0.20 % (chords vs arcs, r/R = 1/20)
  // lateral contraction: dR / R = -nu strain (plane stress, free hoop)
  int mid = 0;  // the ball nearest mid-height, away from both ends
  for (int i = 0; i < sys.particles().size(); ++i)
    if (std::abs(hex.mesh.nodes[i].z() - 0.5 * hex.height) < std::abs(hex.mesh.nodes[mid].z() - 0.5 * hex.height)) mid = i;
  const Vec3 xm = sys.particles().position[mid];
  CHECK((std::hypot(xm.x(), xm.y()) - hex.radius) / hex.radius == Approx(-nu * strain).epsilon(2e-2));  // measured +0.8 %
}
