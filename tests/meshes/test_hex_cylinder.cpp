// Hexagonal-lattice cylinder: topology and geometry against hand-derived facts.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "core/error.hpp"
#include "meshes/hex_cylinder.hpp"
#include "meshes/mesh_report.hpp"

using namespace flexmem::meshes;

namespace {

CylinderSpec spec_with(double ratio, double extension = 0.0) {
  CylinderSpec spec;
  spec.ratio = ratio;
  spec.extension = extension;
  return spec;
}

}  // namespace

TEST_CASE("hex cylinder: node count, Euler characteristic, closed seam", "[meshes]") {
  for (double ratio : {10.0, 23.7, 35.0}) {
    for (double extension : {0.0, 0.005}) {
      const HexCylinder hex = make_hex_cylinder(spec_with(ratio, extension));
      const int total_rows = hex.rows + 2 * hex.extension_rows;
      CHECK(hex.mesh.nodes.size() == static_cast<std::size_t>(hex.balls_per_ring * total_rows));
      const auto edges = unique_edges(hex.mesh);
      const long V = static_cast<long>(hex.mesh.nodes.size());
      const long E = static_cast<long>(edges.size());
      const long F = static_cast<long>(hex.mesh.triangles.size());
      CHECK(V - E + F == 0);  // an open cylinder (annulus) has Euler characteristic 0

      // The only boundary edges are the 2N edges of the two end rings: the seam is closed.
      std::set<int> ends(hex.mesh.node_sets.at("bottom_end").begin(), hex.mesh.node_sets.at("bottom_end").end());
      ends.insert(hex.mesh.node_sets.at("top_end").begin(), hex.mesh.node_sets.at("top_end").end());
      int boundary = 0;
      for (const Edge& e : edges) {
        if (!e.on_boundary()) continue;
        ++boundary;
        CHECK(ends.count(e.nodes[0]) == 1);
        CHECK(ends.count(e.nodes[1]) == 1);
      }
      CHECK(boundary == 2 * hex.balls_per_ring);
    }
  }
}

TEST_CASE("hex cylinder: every interior node has 6 neighbours, end nodes 4", "[meshes]") {
  const HexCylinder hex = make_hex_cylinder(spec_with(12.0, 0.004));
  const auto adjacency = node_adjacency(hex.mesh);
  std::set<int> ends(hex.mesh.node_sets.at("bottom_end").begin(), hex.mesh.node_sets.at("bottom_end").end());
  ends.insert(hex.mesh.node_sets.at("top_end").begin(), hex.mesh.node_sets.at("top_end").end());
  for (int i = 0; i < static_cast<int>(adjacency.size()); ++i) {
    CHECK(adjacency[i].size() == (ends.count(i) ? 4u : 6u));
  }
}

TEST_CASE("hex cylinder: all bonds equal the ring chord, chord vs arc as derived", "[meshes]") {
  const HexCylinder hex = make_hex_cylinder(spec_with(10.0));
  const int N = hex.balls_per_ring;
  CHECK(N == static_cast<int>(std::lround(M_PI * 10.0)));  // N = round(pi R / r)
  const double chord = 2.0 * hex.radius * std::sin(M_PI / N);
  const MeshReport report = make_mesh_report(hex.mesh);
  CHECK(report.edge_min == Approx(chord).epsilon(1e-12));
  CHECK(report.edge_max == Approx(chord).epsilon(1e-12));
  CHECK(report.min_angle_deg == Approx(60.0).epsilon(1e-9));
  CHECK(hex.ball_radius == Approx(chord / 2).epsilon(1e-14));
  // Chord vs arc spacing 2 pi R / N: ratio sin(x)/x with x = pi/N, about 1 - x^2/6.
  const double x = M_PI / N;
  CHECK(chord / (2.0 * M_PI * hex.radius / N) == Approx(1.0 - x * x / 6.0).margin(x * x * x * x / 100.0));
  // Diagonal bonds equal the chord when the row spacing is sqrt(a^2 - (2 R sin(x/2))^2).
  const double half = 2.0 * hex.radius * std::sin(x / 2.0);
  CHECK(hex.row_spacing == Approx(std::sqrt(chord * chord - half * half)).epsilon(1e-12));
  // Actual height is within half a row spacing of the request.
  CHECK(std::abs(hex.height - 0.098) <= 0.5 * hex.row_spacing + 1e-15);
}

TEST_CASE("hex cylinder: area equals the derived faceted value", "[meshes]") {
  for (double ratio : {10.0, 35.0, 100.0}) {
    const HexCylinder hex = make_hex_cylinder(spec_with(ratio));
    const double x = M_PI / hex.balls_per_ring;
    // Each strip of height h holds N triangle pairs of base a and altitude
    // sqrt(h^2 + (R (1 - cos x))^2) (the apex sits on the cylinder, the base chord inside it),
    // so area / (2 pi R H) = (sin x / x) * sqrt(1 + (R (1 - cos x) / h)^2).
    const double sag = hex.radius * (1.0 - std::cos(x));
    const double predicted = std::sin(x) / x * std::sqrt(1.0 + sag * sag / (hex.row_spacing * hex.row_spacing));
    const double area = total_area(hex.mesh);
    CHECK(area / (2.0 * M_PI * hex.radius * hex.height) == Approx(predicted).epsilon(1e-12));
    CHECK(std::abs(predicted - 1.0) < x * x / 6.0 * 1.01);  // faceting error is O(x^2)
  }
}

TEST_CASE("hex cylinder: node sets sit at the platen levels and beyond", "[meshes]") {
  const HexCylinder hex = make_hex_cylinder(spec_with(15.0, 0.006));
  REQUIRE(hex.extension_rows > 0);
  for (int v : hex.mesh.node_sets.at("bottom_ring")) CHECK(hex.mesh.nodes[v].z() == Approx(0.0).margin(1e-15));
  for (int v : hex.mesh.node_sets.at("top_ring")) CHECK(hex.mesh.nodes[v].z() == Approx(hex.height).epsilon(1e-12));
  for (int v : hex.mesh.node_sets.at("bottom_band")) CHECK(hex.mesh.nodes[v].z() <= 1e-15);
  for (int v : hex.mesh.node_sets.at("top_band")) CHECK(hex.mesh.nodes[v].z() >= hex.height - 1e-12);
  CHECK(hex.mesh.node_sets.at("bottom_band").size() ==
        static_cast<std::size_t>(hex.balls_per_ring * (hex.extension_rows + 1)));
  for (int v : hex.mesh.node_sets.at("bottom_end"))
    CHECK(hex.mesh.nodes[v].z() == Approx(-hex.extension).epsilon(1e-12));
  // Every node lies on the cylinder of radius R.
  for (const auto& p : hex.mesh.nodes) CHECK(std::hypot(p.x(), p.y()) == Approx(hex.radius).epsilon(1e-14));
}

TEST_CASE("hex cylinder: triangle normals point away from the axis", "[meshes]") {
  const HexCylinder hex = make_hex_cylinder(spec_with(10.0));
  for (const auto& t : hex.mesh.triangles) {
    const Eigen::Vector3d& a = hex.mesh.nodes[t[0]];
    const Eigen::Vector3d normal = (hex.mesh.nodes[t[1]] - a).cross(hex.mesh.nodes[t[2]] - a);
    const Eigen::Vector3d centre = (a + hex.mesh.nodes[t[1]] + hex.mesh.nodes[t[2]]) / 3.0;
    CHECK(normal.dot(Eigen::Vector3d(centre.x(), centre.y(), 0.0)) > 0.0);
  }
}

TEST_CASE("hex cylinder: invalid input is rejected with the parameter named", "[meshes]") {
  CylinderSpec bad;
  bad.radius = -1.0;
  CHECK_THROWS_WITH(make_hex_cylinder(bad), Catch::Contains("radius = -1"));
  bad = CylinderSpec{};
  bad.height = std::nan("");
  CHECK_THROWS_WITH(make_hex_cylinder(bad), Catch::Contains("height"));
  bad = CylinderSpec{};
  bad.ratio = 1.5;  // round(pi * 1.5) = 5 balls per ring
  CHECK_THROWS_WITH(make_hex_cylinder(bad), Catch::Contains("at least 6"));
  bad = CylinderSpec{};
  bad.extension = -0.01;
  CHECK_THROWS_WITH(make_hex_cylinder(bad), Catch::Contains("extension"));
  bad = CylinderSpec{};
  bad.ball_radius = 0.0;
  CHECK_THROWS_WITH(make_hex_cylinder(bad), Catch::Contains("ball-radius"));
}
