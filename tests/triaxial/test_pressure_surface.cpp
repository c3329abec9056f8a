// Where Eq. 27 acts decides the effective sigma_3: on a cylindrical membrane of node radius R
// whose contact surface lies r inside, the pressure's total radial force, spread over the
// specimen's lateral surface 2 pi (R - r) H, is p when the pressure acts on the contact surface
// and p R / (R - r) when it acts on the nodes (closed forms; the mesh's polygon error is ~0.2 %).
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/membrane_pressure.hpp"
#include "meshes/hex_cylinder.hpp"
#include "triaxial/specimen_volume.hpp"

using namespace flexmem;

namespace {

// Sum of the radial components of the nodal forces, N.
double radial_force(const std::vector<Eigen::Vector3d>& nodes, const std::vector<Eigen::Vector3d>& forces) {
  double sum = 0.0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const Eigen::Vector3d er = Eigen::Vector3d(nodes[k].x(), nodes[k].y(), 0.0).normalized();
    sum += forces[k].dot(er);
  }
  return sum;
}

}  // namespace

TEST_CASE("membrane pressure: on the contact surface the effective sigma_3 is the applied one", "[pressure_surface]") {
  meshes::CylinderSpec spec;
  spec.radius = 0.022;
  spec.height = 0.044;
  spec.ball_radius = 0.022 / 20.0;  // R / r = 20, the default case
  spec.extension = 0.0;
  const meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  const double p = 50e3, R = hex.radius, r = hex.ball_radius, H = hex.height;
  const auto& nodes = hex.mesh.nodes;
  const auto contact = triaxial::offset_surface(hex.mesh.triangles, nodes, r);
  // Inward force (pressure pushes against the outward normals): minus the radial sum.
  const double on_contact = -radial_force(nodes, dem::membrane_pressure_forces(hex.mesh.triangles, contact, p));
  const double on_nodes = -radial_force(nodes, dem::membrane_pressure_forces(hex.mesh.triangles, nodes, p));
  const double lateral = 2.0 * M_PI * (R - r) * H;  // the specimen's side, where the contacts act
  CHECK(on_contact / lateral == Approx(p).epsilon(0.005));
  CHECK(on_nodes / lateral == Approx(p * R / (R - r)).epsilon(0.005));  // ~5 % too high at R / r = 20
}
