// Specimen volume by Eq. 28 and Eq. 29 against the exact volume of the faceted hexagonal-lattice
// cylinder (prismatoid rule), against cross-sections integrated by Simpson's rule, and against
// pi R^2 H with the faceting correction derived below.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "triaxial/specimen_volume.hpp"
#include "meshes/hex_cylinder.hpp"

using flexmem::triaxial::specimen_volume;
using Eigen::Vector3d;

namespace {

flexmem::meshes::HexCylinder tube(double R, double H, double ratio, double extension) {
  flexmem::meshes::CylinderSpec spec;
  spec.radius = R;
  spec.height = H;
  spec.ratio = ratio;
  spec.extension = extension;
  return flexmem::meshes::make_hex_cylinder(spec);
}

// Volume of one antiprism band of height h between regular N-gons of circumradius r rotated by
// pi/N (prismatoid rule, exact): h/6 (A1 + A2 + 4 Am) with A1 = A2 = N/2 r^2 sin(2pi/N) and Am the
// 2N-gon through the lateral-edge midpoints (circumradius r cos(pi/2N)).
double band_volume(double r, int N, double h) {
  return h / 6.0 * N * r * r * (std::sin(2 * M_PI / N) + 4 * std::pow(std::cos(M_PI / (2 * N)), 2) * std::sin(M_PI / N));
}

// Cross-section area of the mesh at height z: intersect the edges crossing z, sort by angle, shoelace.
double section_area(const flexmem::meshes::SurfaceMesh& m, double z) {
  std::vector<Vector3d> pts;
  for (const auto& e : flexmem::meshes::unique_edges(m)) {
    const Vector3d& a = m.nodes[e.nodes[0]];
    const Vector3d& b = m.nodes[e.nodes[1]];
    if ((a.z() - z) * (b.z() - z) < 0.0) pts.push_back(a + (z - a.z()) / (b.z() - a.z()) * (b - a));
  }
  std::sort(pts.begin(), pts.end(), [](const Vector3d& p, const Vector3d& q) {
    return std::atan2(p.y(), p.x()) < std::atan2(q.y(), q.x());
  });
  double area = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vector3d& p = pts[i];
    const Vector3d& q = pts[(i + 1) % pts.size()];
    area += 0.5 * (p.x() * q.y() - q.x() * p.y());
  }
  return area;
}

}  // namespace

TEST_CASE("specimen volume: undeformed membrane, both methods, faceting correction", "[specimen_volume]") {
  const double R = 0.0354 + 0.925 * 0.001, ratio = 35.0;
  const auto hex = tube(R, 0.1381, ratio, 0.01);
  const int N = hex.balls_per_ring;
  for (double offset : {0.0, hex.ball_radius}) {
    const auto v = specimen_volume(hex.mesh.triangles, hex.mesh.nodes, 0.0, hex.height, offset);
    const double r = R - offset;  // interior nodes move radially inward by the offset (symmetric fans)
    const double exact = (hex.rows - 1) * band_volume(r, N, hex.row_spacing);
    CHECK(v.divergence == Approx(exact).epsilon(1e-11));
    CHECK(v.radial_polyhedron == Approx(exact).epsilon(1e-11));
    // Platen faces are the regular N-gons at the ring rows.
    CHECK(v.top_area == Approx(0.5 * N * r * r * std::sin(2 * M_PI / N)).epsilon(1e-11));
    CHECK(v.bottom_area == Approx(v.top_area).epsilon(1e-12));
    // Faceting correction: expanding the band formula, V = pi r^2 H (1 - pi^2 / (2 N^2) + O(N^-4)).
    const double cylinder = M_PI * r * r * hex.height;
    CHECK(v.divergence / cylinder == Approx(1.0 - M_PI * M_PI / (2.0 * N * N)).epsilon(2e-7));
    CHECK(v.divergence / cylinder == Approx(1.0).epsilon(5e-4));  // N = 110: correction 4.1e-4
  }
}

TEST_CASE("specimen volume: platens between rows, cross-sections by Simpson", "[specimen_volume]") {
  const auto hex = tube(0.02, 0.05, 10.0, 0.008);
  const double s = hex.row_spacing;
  const double zb = 0.3 * s, zt = hex.height - 0.45 * s;
  const auto v = specimen_volume(hex.mesh.triangles, hex.mesh.nodes, zb, zt);
  // The section area is quadratic in z inside a band, so Simpson's rule per band piece is exact.
  double expected = 0.0;
  for (double z0 = -hex.extension; z0 < hex.height + hex.extension - 0.5 * s; z0 += s) {
    const double lo = std::max(z0, zb), hi = std::min(z0 + s, zt);
    if (hi <= lo) continue;
    const double e = 1e-9 * s;  // stay off the rows, where the section is a vertex polygon
    expected += (hi - lo) / 6.0 *
                (section_area(hex.mesh, lo + e) + 4 * section_area(hex.mesh, 0.5 * (lo + hi)) + section_area(hex.mesh, hi - e));
  }
  CHECK(v.divergence == Approx(expected).epsilon(1e-7));
  CHECK(v.radial_polyhedron == Approx(v.divergence).epsilon(1e-12));
  CHECK(v.top_area == Approx(section_area(hex.mesh, zt)).epsilon(1e-12));
  CHECK(v.bottom_area == Approx(section_area(hex.mesh, zb)).epsilon(1e-12));
  CHECK(v.height == Approx(zt - zb));
}

TEST_CASE("specimen volume: barrelled membrane, translation, open ends at the platens", "[specimen_volume]") {
  const double R = 0.025;
  const auto hex = tube(R, 0.1, 25.0, 0.0);  // no extension: the tube ends on the platen planes
  auto nodes = hex.mesh.nodes;
  const double H = hex.height, b = 0.06;
  for (auto& x : nodes) {
    const double grow = 1.0 + b * std::sin(M_PI * x.z() / H);
    x.x() *= grow;
    x.y() *= grow;
  }
  const auto v = specimen_volume(hex.mesh.triangles, nodes, 0.0, H);
  CHECK(v.radial_polyhedron == Approx(v.divergence).epsilon(1e-12));  // star-shaped: Eq. 28 = Eq. 29
  // Continuum: int pi R^2 (1 + b sin)^2 dz = pi R^2 H (1 + 4b/pi + b^2/2), less faceting and chord sag.
  const int N = hex.balls_per_ring;
  const double continuum = M_PI * R * R * H * (1.0 + 4.0 * b / M_PI + b * b / 2.0);
  CHECK(v.divergence / continuum == Approx(1.0 - M_PI * M_PI / (2.0 * N * N)).epsilon(1e-3));

  const Vector3d shift(0.11, -0.23, 0.37);
  auto moved = nodes;
  for (auto& x : moved) x += shift;
  const auto w = specimen_volume(hex.mesh.triangles, moved, shift.z(), H + shift.z());
  CHECK(w.divergence == Approx(v.divergence).epsilon(1e-11));
  CHECK(w.radial_polyhedron == Approx(v.radial_polyhedron).epsilon(1e-11));
}

TEST_CASE("specimen volume: offset surface and bad input", "[specimen_volume]") {
  const auto hex = tube(0.02, 0.04, 12.0, 0.005);
  const auto moved = flexmem::triaxial::offset_surface(hex.mesh.triangles, hex.mesh.nodes, 0.001);
  const int interior = hex.balls_per_ring * (hex.extension_rows + 2) + 3;
  const Vector3d& x = moved[interior];
  CHECK(std::hypot(x.x(), x.y()) == Approx(0.019).epsilon(1e-12));
  CHECK(x.z() == Approx(hex.mesh.nodes[interior].z()).margin(1e-15));
  CHECK_THROWS_AS(specimen_volume(hex.mesh.triangles, hex.mesh.nodes, 0.02, 0.01), flexmem::Error);
  CHECK_THROWS_AS(specimen_volume(hex.mesh.triangles, hex.mesh.nodes, 0.0, 0.02, -1e-3), flexmem::Error);
  CHECK_THROWS_AS(specimen_volume(hex.mesh.triangles, hex.mesh.nodes, 1.0, 2.0), flexmem::Error);
}

namespace {

// Eq. 29 as the paper prints it, |tetrahedra| from c plus the two platen cones, for a tube ending
// on the platen planes (no clipping): what the signed sum replaces.
double unsigned_radial_polyhedron(const std::vector<std::array<int, 3>>& triangles, const std::vector<Vector3d>& x,
                                  const Vector3d& c, double end_area, double height) {
  double sum = 0.0;
  for (const auto& t : triangles) sum += std::abs((x[t[0]] - c).cross(x[t[1]] - c).dot(x[t[2]] - c)) / 6.0;
  return sum + end_area * height / 3.0;
}

}  // namespace

TEST_CASE("specimen volume: L-shaped prism not star-shaped from the apex, clipped at the platens", "[specimen_volume]") {
  // Lateral surface of a prism over the L of three a x a squares (area 3 a^2, counter-clockwise),
  // each side split in 4, from z = -e to H + e in 7 rows; the platens cut it between rows.
  const double a = 0.02, e = 0.004, H = 0.05;
  const std::vector<Eigen::Vector2d> corners = {{0, 0}, {2 * a, 0}, {2 * a, a}, {a, a}, {a, 2 * a}, {0, 2 * a}};
  std::vector<Eigen::Vector2d> ring;
  for (std::size_t k = 0; k < corners.size(); ++k)
    for (int j = 0; j < 4; ++j) ring.push_back(corners[k] + (corners[(k + 1) % corners.size()] - corners[k]) * (j / 4.0));
  const int n = static_cast<int>(ring.size()), levels = 7;
  std::vector<Vector3d> x;
  for (int l = 0; l < levels; ++l)
    for (const auto& p : ring) x.emplace_back(p.x(), p.y(), -e + (H + 2 * e) * l / (levels - 1));
  std::vector<std::array<int, 3>> triangles;
  for (int l = 0; l + 1 < levels; ++l)
    for (int i = 0; i < n; ++i) {
      const int p = l * n + i, q = l * n + (i + 1) % n;  // outward normal: (edge x z) for a CCW polygon
      triangles.push_back({p, q, q + n});
      triangles.push_back({p, q + n, p + n});
    }
  const double zb = 0.0, zt = H;  // between rows: the top and bottom rows of triangles are clipped
  // Apex in the lower arm at (1.7a, 0.3a): the face x = a, a < y < 2a faces away from it.
  const Vector3d c(1.7 * a, 0.3 * a, 0.5 * H);
  const auto v = specimen_volume(triangles, x, zb, zt, 0.0, c);
  const double exact = 3 * a * a * (zt - zb);  // prism: base area x height
  CHECK(v.divergence == Approx(exact).epsilon(1e-12));
  CHECK(v.radial_polyhedron == Approx(exact).epsilon(1e-12));
  CHECK(v.top_area == Approx(3 * a * a).epsilon(1e-12));
  CHECK(v.bottom_area == Approx(3 * a * a).epsilon(1e-12));

  // The paper's |.| turns that face's tetrahedra (volume area a H x distance 0.7 a / 3) positive:
  // it over-counts by 2 x 0.7 a^2 H / 3, i.e. 15.6 %. Same mesh cut at the platens, no clipping:
  std::vector<Vector3d> y = x;
  for (auto& p : y) p.z() = std::clamp(p.z(), zb, zt);
  const double old = unsigned_radial_polyhedron(triangles, y, c, 3 * a * a, zt - zb);
  CHECK(old == Approx(exact + 2.0 * 0.7 * a * a * (zt - zb) / 3.0).epsilon(1e-12));
  const auto w = specimen_volume(triangles, y, zb, zt, 0.0, c);
  CHECK(w.radial_polyhedron == Approx(exact).epsilon(1e-12));
}

TEST_CASE("specimen volume: membrane folded into grooves, cross-sections by Simpson", "[specimen_volume]") {
  // Two rows near the platens pushed 3 mm inwards (the membrane entering the surface voids): seen
  // from the apex at mid-height, the flank of each groove on its platen's side faces away.
  const auto hex = tube(0.025, 0.1, 25.0, 0.0);
  auto mesh = hex.mesh;
  const double s = hex.row_spacing, depth = 0.003;
  for (auto& p : mesh.nodes) {
    const bool top_groove = std::abs(p.z() - (hex.height - 2 * s)) < 0.1 * s;
    const bool bottom_groove = std::abs(p.z() - 2 * s) < 0.1 * s;
    if (top_groove || bottom_groove) {
      const double r = std::hypot(p.x(), p.y());
      p.x() *= (r - depth) / r;
      p.y() *= (r - depth) / r;
    }
  }
  const Vector3d c(0.0, 0.0, 0.5 * hex.height);
  int facing_away = 0;
  for (const auto& t : mesh.triangles) {
    const Vector3d& p = mesh.nodes[t[0]];
    if ((p - c).cross(mesh.nodes[t[1]] - c).dot(mesh.nodes[t[2]] - c) < 0.0) ++facing_away;
  }
  REQUIRE(facing_away >= 2 * hex.balls_per_ring);  // not star-shaped from c

  const auto v = specimen_volume(mesh.triangles, mesh.nodes, 0.0, hex.height, 0.0, c);
  // Every band has its vertices on two planes, so its section area is quadratic in z: Simpson is exact.
  double expected = 0.0;
  for (int k = 0; k + 1 < hex.rows; ++k) {
    const double lo = k * s, hi = (k + 1) * s, eps = 1e-9 * s;
    expected += s / 6.0 * (section_area(mesh, lo + eps) + 4 * section_area(mesh, 0.5 * (lo + hi)) + section_area(mesh, hi - eps));
  }
  CHECK(v.divergence == Approx(expected).epsilon(1e-7));
  CHECK(v.radial_polyhedron == Approx(expected).epsilon(1e-7));
  const double old = unsigned_radial_polyhedron(mesh.triangles, mesh.nodes, c, v.top_area, hex.height);
  INFO("grooved tube: exact " << expected << " m^3, unsigned Eq. 29 " << old << " m^3 (+" << 100 * (old / expected - 1) << " %)");
  CHECK(old > expected * 1.05);  // the paper's |.| over-counts by about 10 % here
}
