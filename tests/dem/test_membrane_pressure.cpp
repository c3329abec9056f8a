// Eq. 27 follower-pressure forces, checked against conservation (closed surface), the
// virtual-work identity F_i = -p dV/dx_i with an independently computed volume, and the
// continuum pressure p on an undeformed hexagonal-lattice cylinder.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "dem/membrane_pressure.hpp"
#include "meshes/hex_cylinder.hpp"

using flexmem::dem::membrane_pressure_forces;
using Eigen::Vector3d;

namespace {

// Hex tube closed by two flat fans from centre nodes on the axis (outward normals).
flexmem::meshes::SurfaceMesh closed_cylinder(double R, double H, double ratio, flexmem::meshes::HexCylinder* info) {
  flexmem::meshes::CylinderSpec spec;
  spec.radius = R;
  spec.height = H;
  spec.ratio = ratio;
  auto hex = flexmem::meshes::make_hex_cylinder(spec);
  auto mesh = hex.mesh;
  const int bottom = static_cast<int>(mesh.nodes.size());
  mesh.nodes.emplace_back(0.0, 0.0, 0.0);
  const int top = bottom + 1;
  mesh.nodes.emplace_back(0.0, 0.0, hex.height);
  const auto& b = mesh.node_sets.at("bottom_end");
  const auto& t = mesh.node_sets.at("top_end");
  const int n = hex.balls_per_ring;
  for (int j = 0; j < n; ++j) {
    mesh.triangles.push_back({bottom, b[(j + 1) % n], b[j]});  // normal -z
    mesh.triangles.push_back({top, t[j], t[(j + 1) % n]});     // normal +z
  }
  *info = hex;
  return mesh;
}

// Enclosed volume as the sum of signed tetrahedra from the origin (independent of Eq. 27/28 code).
double tetra_volume(const flexmem::meshes::SurfaceMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) v += m.nodes[t[0]].dot(m.nodes[t[1]].cross(m.nodes[t[2]])) / 6.0;
  return v;
}

}  // namespace

TEST_CASE("membrane pressure: forces on a closed cylinder sum to zero", "[membrane_pressure]") {
  flexmem::meshes::HexCylinder hex;
  const auto mesh = closed_cylinder(0.035, 0.14, 35.0, &hex);
  const double p = 50e3;
  const auto f = membrane_pressure_forces(mesh.triangles, mesh.nodes, p);
  Vector3d sum = Vector3d::Zero(), moment = Vector3d::Zero();
  double scale = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    sum += f[i];
    moment += mesh.nodes[i].cross(f[i]);
    scale += f[i].norm();
  }
  // A uniform pressure on a closed surface has zero resultant and zero moment.
  CHECK(sum.norm() < 1e-12 * scale);
  CHECK(moment.norm() < 1e-12 * scale * 0.14);
}

TEST_CASE("membrane pressure: virtual work, F_i = -p dV/dx_i", "[membrane_pressure]") {
  flexmem::meshes::HexCylinder hex;
  auto mesh = closed_cylinder(0.02, 0.05, 12.0, &hex);
  const double p = 1e5;
  const auto f = membrane_pressure_forces(mesh.triangles, mesh.nodes, p);
  // Sum over the fan of (x_b - x_a) x (x_c - x_a) / 6 is dV/dx_a, so Eq. 27 is work-conjugate to V.
  for (int node : {0, 5, hex.balls_per_ring * 3 + 2, static_cast<int>(mesh.nodes.size()) - 1}) {
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-7;
      auto plus = mesh, minus = mesh;
      plus.nodes[node][k] += h;
      minus.nodes[node][k] -= h;
      const double dVdx = (tetra_volume(plus) - tetra_volume(minus)) / (2.0 * h);
      CHECK(f[node][k] == Approx(-p * dVdx).margin(1e-6 * f[node].norm()));
    }
  }
}

TEST_CASE("membrane pressure: radial pressure on an undeformed cylinder", "[membrane_pressure]") {
  flexmem::meshes::HexCylinder hex;
  const double R = 0.035, p = 50e3;
  const auto mesh = closed_cylinder(R, 0.14, 35.0, &hex);
  const auto f = membrane_pressure_forces(mesh.triangles, mesh.nodes, p);
  const int N = hex.balls_per_ring;
  // Scaling x, y by (1 + e) scales V by (1 + e)^2, so sum F.rho = -2 p V; V of the faceted
  // tube (antiprism bands, prismatoid rule, vertex radius R) is H N R^2 [sin(2pi/N) + 4 cos^2(pi/2N) sin(pi/N)] / 6.
  const double V = hex.height * N * R * R * (std::sin(2 * M_PI / N) + 4 * std::pow(std::cos(M_PI / (2 * N)), 2) * std::sin(M_PI / N)) / 6.0;
  double radial_work = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) radial_work += f[i].x() * mesh.nodes[i].x() + f[i].y() * mesh.nodes[i].y();
  CHECK(radial_work == Approx(-2.0 * p * V).epsilon(1e-12));

  // Each interior node carries a third of its six equilateral triangles, sqrt(3)/2 a^2, so its radial
  // force is p times that area up to the facet tilt (cos of half the angle between facets, 1 - O(1/N^2)).
  const double a = 2.0 * hex.ball_radius;
  const double nodal_area = std::sqrt(3.0) / 2.0 * a * a;
  const int interior = N * (hex.rows / 2);
  const Vector3d& x = mesh.nodes[interior];
  const Vector3d radial(x.x() / R, x.y() / R, 0.0);
  CHECK(-f[interior].dot(radial) / nodal_area == Approx(p).epsilon(2e-3));
  CHECK(std::abs(f[interior].z()) < 1e-9 * f[interior].norm());  // symmetric fan: no axial force
  // Tangential component vanishes by symmetry of the fan about the node's meridian plane.
  CHECK(std::abs(f[interior].dot(Vector3d(-radial.y(), radial.x(), 0.0))) < 1e-9 * f[interior].norm());
}

TEST_CASE("membrane pressure: follower load turns with the surface", "[membrane_pressure]") {
  // One triangle in the xy-plane, normal +z; rotated by 90 degrees about x its force follows the normal.
  std::vector<std::array<int, 3>> tri{{0, 1, 2}};
  std::vector<Vector3d> x{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  auto f = membrane_pressure_forces(tri, x, 6.0);
  for (const auto& fi : f) CHECK((fi - Vector3d(0, 0, -1.0)).norm() < 1e-15);  // -p S n / 3 = -6 * 0.5 / 3
  std::vector<Vector3d> turned{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  f = membrane_pressure_forces(tri, turned, 6.0);
  for (const auto& fi : f) CHECK((fi - Vector3d(0, 1.0, 0)).norm() < 1e-15);
  std::vector<Vector3d> forces(3, Vector3d::Zero());
  flexmem::dem::add_membrane_pressure_forces(tri, {}, x, 6.0, forces);
  CHECK(forces[0].norm() == 0.0);
  CHECK_THROWS_AS(flexmem::dem::add_membrane_pressure_forces(tri, {1}, x, 6.0, forces), flexmem::Error);
}
