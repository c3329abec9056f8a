// Sphere-triangle contact: closest point against brute force, one contact per feature,
// exact momentum transfer to the nodes.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <random>

#include "coupling/sphere_triangle_contact.hpp"
#include "tests/support/flat_meshes.hpp"

using namespace flexmem::coupling;
using Eigen::Vector3d;

namespace {

using flexmem::testing::flat_lattice;

std::vector<int> all_triangles(const flexmem::meshes::SurfaceMesh& mesh) {
  std::vector<int> ids(mesh.triangles.size());
  std::iota(ids.begin(), ids.end(), 0);
  return ids;
}

std::vector<SphereTriangleContact> contacts_on(const flexmem::meshes::SurfaceMesh& mesh, const Vector3d& centre,
                                               double radius) {
  const SurfaceTopology topology = make_surface_topology(mesh);
  const std::vector<int> candidates = all_triangles(mesh);
  return sphere_triangle_contacts(centre, radius, 0.0, mesh.nodes, mesh.triangles, topology, candidates);
}

}  // namespace

TEST_CASE("sphere-triangle: closest point matches a brute-force search", "[coupling][contact]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3d a(0, 0, 0), b(1, 0.1, 0.2), c(0.3, 0.9, -0.1);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d p(2 * u(rng), 2 * u(rng), u(rng));
    const ClosestPoint q = closest_point_on_triangle(p, a, b, c);
    CHECK((q.barycentric[0] * a + q.barycentric[1] * b + q.barycentric[2] * c - q.point).norm() < 1e-12);
    CHECK(q.barycentric.minCoeff() >= -1e-14);
    CHECK(q.barycentric.sum() == Approx(1.0).epsilon(1e-14));
    // Sample the triangle on a 200 x 200 barycentric grid: nothing is closer than q.
    double best = 1e300;
    const int n = 200;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double s = double(i) / n, t = double(j) / n;
        best = std::min(best, (a + s * (b - a) + t * (c - a) - p).norm());
      }
    const double found = (q.point - p).norm();
    CHECK(found <= best + 1e-12);
    CHECK(best - found < 2e-2);  // grid spacing ~ 1/200 of the edge; sampled optimum is near
  }
}

TEST_CASE("sphere-triangle: a sphere on a vertex shared by six triangles gets one contact", "[coupling][contact]") {
  const double a = 1e-3;
  const auto mesh = flat_lattice(6, 6, a);
  const int vertex = 2 * 6 + 2;  // interior node of row 2 (unshifted row)
  REQUIRE(make_surface_topology(mesh).triangles_at_node[vertex] == 6);
  const double radius = 0.4e-3, height = 0.39e-3;
  for (const Vector3d& offset : {Vector3d(0, 0, 1), Vector3d(0.2, 0.1, 1).normalized()}) {
    // Sphere centre on the normal through the vertex, or on a slanted line through it: the
    // surface is flat, so the overlap is r - (height above the plane) either way.
    const Vector3d centre = mesh.nodes[vertex] + height * offset;
    const auto contacts = contacts_on(mesh, centre, radius);
    REQUIRE(contacts.size() == 1);
    CHECK(contacts[0].overlap == Approx(radius - centre.z()).epsilon(1e-12));
    CHECK(contacts[0].normal.z() == Approx(1.0).epsilon(1e-12));
  }
  // Exactly over the vertex: the contact point is the vertex, normal +z.
  const auto on_vertex = contacts_on(mesh, mesh.nodes[vertex] + Vector3d(0, 0, height), radius);
  REQUIRE(on_vertex.size() == 1);
  CHECK((on_vertex[0].point - mesh.nodes[vertex]).norm() < 1e-15);
  CHECK(on_vertex[0].overlap == Approx(radius - height).epsilon(1e-12));
}

TEST_CASE("sphere-triangle: a large sphere on a flat mesh anywhere gets exactly one contact", "[coupling][contact]") {
  const double a = 1e-3;
  const auto mesh = flat_lattice(14, 14, a);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(4e-3, 8e-3);
  const double radius = 3e-3;  // three times the element size: its overlap disc spans many triangles
  for (int trial = 0; trial < 100; ++trial) {
    const double height = radius - 2e-4;
    const Vector3d centre(u(rng), u(rng), height);
    const auto contacts = contacts_on(mesh, centre, radius);
    REQUIRE(contacts.size() == 1);
    CHECK(contacts[0].overlap == Approx(radius - height).epsilon(1e-9));  // plane: r - z
    CHECK(contacts[0].normal.z() == Approx(1.0).epsilon(1e-12));
  }
}

TEST_CASE("sphere-triangle: a sphere in a concave crease touches both faces", "[coupling][contact]") {
  // Two triangles meeting at the x axis at a 90 degree valley; the sphere sits in it.
  flexmem::meshes::SurfaceMesh mesh;
  mesh.nodes = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0.5, 1, 1), Vector3d(0.5, -1, 1)};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
  const double s = std::sqrt(0.5);
  const Vector3d centre(0.5, 0.0, 0.3 / s);  // distance 0.3 from each face plane
  const auto contacts = contacts_on(mesh, centre, 0.35);
  REQUIRE(contacts.size() == 2);
  for (const auto& c : contacts) CHECK(c.overlap == Approx(0.05).epsilon(1e-9));
}

TEST_CASE("sphere-triangle: node reactions conserve force and moment exactly", "[coupling][contact]") {
  const Vector3d a(0.1, 0.2, 0.3), b(1.1, 0.0, 0.5), c(0.4, 1.2, 0.1);
  const Vector3d w(0.2, 0.5, 0.3);
  const Vector3d point = w[0] * a + w[1] * b + w[2] * c;
  const Vector3d force(0.3, -1.2, 2.0);
  const auto f = node_reactions(w, force);
  CHECK((f[0] + f[1] + f[2] + force).norm() < 1e-15);
  const Vector3d moment = a.cross(f[0]) + b.cross(f[1]) + c.cross(f[2]) + point.cross(force);
  CHECK(moment.norm() < 1e-14);
}

#include "coupling/triangle_bins.hpp"
#include "meshes/hex_cylinder.hpp"

TEST_CASE("triangle bins: candidates include every triangle within reach", "[coupling][contact]") {
  flexmem::meshes::CylinderSpec spec;
  spec.ratio = 10.0;
  spec.height = 0.03;
  const auto hex = flexmem::meshes::make_hex_cylinder(spec);
  const double radius = 3.5e-3;
  const TriangleBins bins(hex.mesh.nodes, hex.mesh.triangles, 4e-3, radius);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), rad(0.015, 0.028), z(-0.005, 0.035);
  std::vector<int> found;
  for (int trial = 0; trial < 300; ++trial) {
    const double t = angle(rng), r = rad(rng);
    const Vector3d p(r * std::cos(t), r * std::sin(t), z(rng));
    bins.candidates(p, found);
    for (int k = 0; k < static_cast<int>(hex.mesh.triangles.size()); ++k) {
      const auto& tri = hex.mesh.triangles[k];
      const ClosestPoint q = closest_point_on_triangle(p, hex.mesh.nodes[tri[0]], hex.mesh.nodes[tri[1]],
                                                       hex.mesh.nodes[tri[2]]);
      if ((q.point - p).norm() < radius) CHECK(std::binary_search(found.begin(), found.end(), k));
    }
  }
}
