// Specimen volume by Eq. 28 and Eq. 29 against the exact volume of the faceted hexagonal-lattice
// cylinder (prismatoid rule), against cross-sections integrated by Simpson's rule, and against
// pi R^2 H with the faceting correction derived below.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "meshes/error.hpp"
#include "dem/specimen_volume.hpp"
#include "meshes/hex_cylinder.hpp"

using flexmem::dem::specimen_volume;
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
  const auto moved = flexmem::dem::offset_surface(hex.mesh.triangles, hex.mesh.nodes, 0.001);
  const int interior = hex.balls_per_ring * (hex.extension_rows + 2) + 3;
  const Vector3d& x = moved[interior];
  CHECK(std::hypot(x.x(), x.y()) == Approx(0.019).epsilon(1e-12));
  CHECK(x.z() == Approx(hex.mesh.nodes[interior].z()).margin(1e-15));
  CHECK_THROWS_AS(specimen_volume(hex.mesh.triangles, hex.mesh.nodes, 0.02, 0.01), flexmem::Error);
  CHECK_THROWS_AS(specimen_volume(hex.mesh.triangles, hex.mesh.nodes, 0.0, 0.02, -1e-3), flexmem::Error);
  CHECK_THROWS_AS(specimen_volume(hex.mesh.triangles, hex.mesh.nodes, 1.0, 2.0), flexmem::Error);
}
