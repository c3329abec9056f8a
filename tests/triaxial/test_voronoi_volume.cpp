// Voronoi specimen volume and core porosity against a simple cubic lattice (every cell a^3), the
// exact volume of the polygonal rigid wall, and the volume enclosed by the offset hexagonal-lattice
// membrane, plain and dented, by the divergence theorem and the prismatoid rule computed here.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "meshes/hex_cylinder.hpp"
#include "triaxial/specimen_generation.hpp"
#include "triaxial/voronoi_volume.hpp"

using namespace flexmem::triaxial;
using Eigen::Vector3d;
using Triangles = std::vector<std::array<int, 3>>;

namespace {

double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

// Square tube |x|, |y| <= half around the z axis from z0 to z1, each side an nu x nv grid of
// quads split along one diagonal; normals point outwards.
void square_tube(double half, double z0, double z1, int nu, int nv, std::vector<Vector3d>& nodes, Triangles& tris) {
  const Vector3d corner[4] = {{half, -half, 0}, {half, half, 0}, {-half, half, 0}, {-half, -half, 0}};
  for (int side = 0; side < 4; ++side) {
    const Vector3d a = corner[side], b = corner[(side + 1) % 4];
    const int base = static_cast<int>(nodes.size());
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) nodes.push_back(a + (b - a) * i / nu + Vector3d(0, 0, z0 + (z1 - z0) * j / nv));
    auto id = [&](int i, int j) { return base + j * (nu + 1) + i; };
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        // Going a -> b is counter-clockwise seen from above, so (along, up) is outward.
        tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
  }
}

struct Spheres {
  std::vector<Vector3d> centres;
  std::vector<double> radii;
};

Spheres random_spheres(int n, double r_min, double r_max, double cylinder_radius, double height, std::uint64_t seed) {
  SeededRandom rng(seed);
  Spheres s;
  s.radii = sample_radii(n, r_min, r_max, rng);
  s.centres = place_in_cylinder(s.radii, cylinder_radius, 0.0, height, rng);
  return s;
}

// R = 15 mm, H = 30 mm, R / r = 12, with 4 mm of membrane beyond each platen.
flexmem::meshes::HexCylinder small_tube() {
  using flexmem::meshes::MeshKind;
  return flexmem::meshes::make_hex_cylinder({.radius = 0.015,
                                             .height = 0.03,
                                             .ball_radius = {},
                                             .ratio = 12.0,
                                             .extension = 0.004,
                                             .kind = MeshKind::hex,
                                             .element_size = {}});
}

// Simple cubic lattice of spacing a (layers at (k + 1/2) a from z = 0) within radius rho_max of
// the axis, each point moved by up to 0.1 a per axis, radii uniform in [r_min, r_max].
Spheres jittered_lattice(double a, double rho_max, int layers, double r_min, double r_max, std::uint64_t seed) {
  SeededRandom rng(seed);
  Spheres s;
  const int n = static_cast<int>(rho_max / a) + 1;
  for (int k = 0; k < layers; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        if (std::hypot(i * a, j * a) > rho_max) continue;
        const Vector3d jitter(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
        s.centres.push_back(Vector3d(i * a, j * a, (k + 0.5) * a) + 0.2 * a * jitter);
        s.radii.push_back(r_min + (r_max - r_min) * rng.uniform());
      }
  return s;
}

// Volume between z = 0 and z = H enclosed by the triangles lying between them (normals outward) and
// the platens, by the divergence theorem: (1/3) sum x_c . n A over the triangles and the top cap of
// area `top_area` (x . n = 0 on the bottom cap).
double enclosed_volume(const std::vector<Vector3d>& x, const Triangles& tris, double H, double top_area) {
  double v = H * top_area / 3.0;
  for (const auto& t : tris) {
    const Vector3d &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
    if (std::min({a.z(), b.z(), c.z()}) < -1e-12 || std::max({a.z(), b.z(), c.z()}) > H + 1e-12) continue;
    v += (a + b + c).dot((b - a).cross(c - a)) / 18.0;  // centroid (a+b+c)/3 . (area vector (b-a)x(c-a)/2) / 3
  }
  return v;
}

// Simple cubic lattice (spacing a, n x n x m points, radius r) in a square tube of half width
// n a / 2 whose quad diagonals pass through lattice rows (rays through facet edges).
struct CubicLatticeInTube {
  double a, r, half, height;
  std::vector<Vector3d> nodes, centres;
  Triangles tris;
  std::vector<double> radii;
};

CubicLatticeInTube cubic_lattice_in_tube(double a, double r, int n, int m) {
  CubicLatticeInTube t{a, r, 0.5 * n * a, m * a, {}, {}, {}, {}};
  square_tube(t.half, -a, t.height + a, n / 2, m / 2 + 1, t.nodes, t.tris);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) t.centres.emplace_back((i + 0.5) * a - t.half, (j + 0.5) * a - t.half, (k + 0.5) * a);
  t.radii.assign(t.centres.size(), r);
  return t;
}

}  // namespace

TEST_CASE("voronoi volume: simple cubic lattice, every cell a^3", "[voronoi_volume]") {
  const double a = 0.002, r = 0.0009;
  const auto [_a, _r, half, height, nodes, centres, tris, radii] = cubic_lattice_in_tube(a, r, 8, 10);  // 8 x 8 x 10 points
  // Core: the 12 columns at (|x|, |y|) = (a/2, a/2), (a/2, 3a/2), (3a/2, a/2) (not (3a/2, 3a/2):
  // 4.5 a^2 > 1.6^2 a^2) and the 4 rows z = 3.5a .. 6.5a inside [3a, 7a].
  const CoreRegion core{1.6 * a, 0.3 * height, 0.7 * height};

  const auto v = voronoi_volume(centres, radii, 0.0, height, ContactSurface{tris, nodes, 0.0}, core, true);
  REQUIRE(v.cell_volumes.size() == centres.size());
  for (double cell : v.cell_volumes) CHECK(cell == Approx(a * a * a).epsilon(1e-12));
  CHECK(v.total == Approx(4.0 * half * half * height).epsilon(1e-12));
  CHECK(v.core_particles == 12 * 4);
  CHECK(v.core_cells == Approx(v.core_particles * a * a * a).epsilon(1e-12));
  CHECK(v.core_porosity == Approx(1.0 - sphere_volume(r) / (a * a * a)).epsilon(1e-12));
  CHECK(v.core_porosity == Approx(0.6182965).epsilon(1e-6));  // 1 - (4/3) pi 0.45^3
}

TEST_CASE("voronoi volume: random spheres in the rigid wall tile its polygon", "[voronoi_volume]") {
  const double R = 0.02, H = 0.04;
  const Spheres s = random_spheres(500, 0.001, 0.0016, R, H, 7);
  const CoreRegion core = default_core_region(R, 0.0, H, 0.0032);
  for (int sides : {12, 4096}) {
    const auto v = voronoi_volume(s.centres, s.radii, 0.0, H, RigidCylinder{R, sides}, core, true);
    // Cross-section of the circumscribed regular polygon: sides R^2 tan(pi / sides).
    const double prism = sides * R * R * std::tan(M_PI / sides) * H;
    CHECK(v.total == Approx(prism).epsilon(1e-12));
    // No sphere overlaps another or the wall, so each lies inside its own radical cell.
    for (std::size_t i = 0; i < s.radii.size(); ++i) CHECK(v.cell_volumes[i] >= sphere_volume(s.radii[i]));
    CHECK(v.core_porosity > 0.0);
    CHECK(v.core_porosity < 1.0);
  }
  // The default wall (4096 sides) is the cylinder to pi^2 / (3 sides^2) = 2.0e-7 at leading order.
  const auto all = voronoi_volume(s.centres, s.radii, 0.0, H, RigidCylinder{R}, core, true);
  CHECK(all.total / (M_PI * R * R * H) - 1.0 == Approx(M_PI * M_PI / (3.0 * 4096.0 * 4096.0)).epsilon(1e-6));
  // Without cell volumes only the core's cells are computed: the same core to the bit, and the
  // prism's volume for the total, which the whole tessellation above summed cell by cell.
  const auto fast = voronoi_volume(s.centres, s.radii, 0.0, H, RigidCylinder{R}, core);
  CHECK(fast.cell_volumes.empty());
  CHECK(fast.core_particles == all.core_particles);
  CHECK(fast.core_cells == all.core_cells);
  CHECK(fast.core_porosity == all.core_porosity);
  CHECK(fast.total == Approx(all.total).epsilon(1e-12));
  // No core (a specimen narrower than 4 d_max): no cell is needed, the porosity is NaN.
  const auto none = voronoi_volume(s.centres, s.radii, 0.0, H, RigidCylinder{R}, CoreRegion{});
  CHECK(none.total == Approx(all.total).epsilon(1e-12));
  CHECK(std::isnan(none.core_porosity));
}

TEST_CASE("voronoi volume: closed by the offset hexagonal-lattice membrane", "[voronoi_volume]") {
  const auto hex = small_tube();
  const int N = hex.balls_per_ring;
  const double offset = hex.ball_radius, r = hex.radius - offset;
  // Interior rows have symmetric fans: each node moves radially by the offset.
  std::vector<Vector3d> moved = hex.mesh.nodes;
  for (auto& x : moved) x.head<2>() *= r / hex.radius;
  const double divergence =
      enclosed_volume(moved, hex.mesh.triangles, hex.height, 0.5 * N * r * r * std::sin(2 * M_PI / N));
  // Prismatoid rule per antiprism band: h/6 (A1 + A2 + 4 Am), Am the 2N-gon of circumradius r cos(pi/2N).
  const double band = hex.row_spacing / 6.0 * N * r * r *
                      (std::sin(2 * M_PI / N) + 4 * std::pow(std::cos(M_PI / (2 * N)), 2) * std::sin(M_PI / N));
  REQUIRE(divergence == Approx((hex.rows - 1) * band).epsilon(1e-12));

  // A dense jittered lattice: the outer cells reach the membrane, the core cells stay far from it.
  const double a = 0.0025;
  const Spheres s = jittered_lattice(a, r - 0.3 * a, static_cast<int>(hex.height / a), 0.0007, 0.0009, 3);
  const CoreRegion core = default_core_region(r, 0.0, hex.height, 0.0018);
  const ContactSurface membrane{hex.mesh.triangles, hex.mesh.nodes, offset};
  const auto v = voronoi_volume(s.centres, s.radii, 0.0, hex.height, membrane, core, true);
  // The tube is not convex (its ring edges are valleys): cutting cells by facet planes would lose ~1 %.
  CHECK(v.total == Approx(divergence).epsilon(1e-10));
  // Same core cells as with a rigid wall where the membrane is.
  const auto rigid = voronoi_volume(s.centres, s.radii, 0.0, hex.height, RigidCylinder{r}, core, true);
  CHECK(v.core_porosity == Approx(rigid.core_porosity).epsilon(1e-12));
  // Without cell volumes only the core's cells are computed (the same ones, to the bit), and the
  // total is the surface's divergence volume, which the whole tessellation above summed cell by cell.
  const auto fast = voronoi_volume(s.centres, s.radii, 0.0, hex.height, membrane, core);
  CHECK(fast.cell_volumes.empty());
  CHECK(fast.core_particles == v.core_particles);
  CHECK(fast.core_cells == v.core_cells);
  CHECK(fast.core_porosity == v.core_porosity);
  CHECK(fast.total == Approx(v.total).epsilon(1e-10));
}

TEST_CASE("voronoi volume: the same cells bit for bit on any thread count", "[voronoi_volume]") {
  const double R = 0.02, H = 0.04;
  const Spheres s = random_spheres(500, 0.001, 0.0016, R, H, 11);
  const CoreRegion core = default_core_region(R, 0.0, H, 0.0032);
  const auto one = voronoi_volume(s.centres, s.radii, 0.0, H, RigidCylinder{R}, core, true, 1);
  const auto hex = small_tube();
  const Spheres t = jittered_lattice(0.0025, hex.radius - hex.ball_radius - 0.00075, static_cast<int>(hex.height / 0.0025),
                                     0.0007, 0.0009, 5);
  const ContactSurface membrane{hex.mesh.triangles, hex.mesh.nodes, hex.ball_radius};
  const auto one_membrane = voronoi_volume(t.centres, t.radii, 0.0, hex.height, membrane, CoreRegion{}, true, 1);
  for (int threads : {2, 3}) {
    const auto many = voronoi_volume(s.centres, s.radii, 0.0, H, RigidCylinder{R}, core, true, threads);
    CHECK(many.total == one.total);
    CHECK(many.core_porosity == one.core_porosity);
    CHECK(many.cell_volumes == one.cell_volumes);
    const auto many_membrane = voronoi_volume(t.centres, t.radii, 0.0, hex.height, membrane, CoreRegion{}, true, threads);
    CHECK(many_membrane.total == one_membrane.total);
    CHECK(many_membrane.cell_volumes == one_membrane.cell_volumes);
  }
}

TEST_CASE("voronoi volume: membrane draped into a void", "[voronoi_volume]") {
  const auto hex = small_tube();
  const double H = hex.height, R = hex.radius;
  // A dent 1.5 mm deep, cos^2 in angle (|phi| < 0.4) and height (z in [0.3 H, 0.7 H]).
  std::vector<Vector3d> dented = hex.mesh.nodes;
  for (auto& x : dented) {
    const double phi = std::atan2(x.y(), x.x()), u = (x.z() - 0.5 * H) / (0.2 * H);
    if (std::abs(phi) >= 0.4 || std::abs(u) >= 1.0) continue;
    const double depth = 0.0015 * std::pow(std::cos(0.5 * M_PI * phi / 0.4) * std::cos(0.5 * M_PI * u), 2);
    x.head<2>() *= (R - depth) / R;
  }
  const int N = hex.balls_per_ring;
  const double inside = enclosed_volume(dented, hex.mesh.triangles, H, 0.5 * N * R * R * std::sin(2 * M_PI / N));
  const double a = 0.0025;
  const Spheres s = jittered_lattice(a, R - 1.5 * a, static_cast<int>(H / a), 0.0007, 0.0009, 5);
  const CoreRegion core = default_core_region(R, 0.0, H, 0.0018);
  const ContactSurface membrane{hex.mesh.triangles, dented, 0.0};
  const auto v = voronoi_volume(s.centres, s.radii, 0.0, H, membrane, core, true);
  CHECK(v.total == Approx(inside).epsilon(1e-10));
  const auto fast = voronoi_volume(s.centres, s.radii, 0.0, H, membrane, core);
  CHECK(fast.core_porosity == v.core_porosity);
  CHECK(fast.total == Approx(v.total).epsilon(1e-10));
}

TEST_CASE("voronoi volume: bad input names the value", "[voronoi_volume]") {
  using Catch::Contains;
  const double R = 0.02, H = 0.04;
  const std::vector<Vector3d> one{{0.0, 0.0, 0.02}}, two{{0.0, 0.0, 0.01}, {0.001, 0.0, 0.03}};
  const std::vector<double> r1{0.001}, r2{0.001, 0.001};
  const CoreRegion core{0.01, 0.01, 0.03};
  const RigidCylinder wall{R};
  CHECK_THROWS_WITH(voronoi_volume(two, r1, 0.0, H, wall, core), Contains("2 centres but 1 radii"));
  CHECK_THROWS_WITH(voronoi_volume(two, {0.001, 0.0}, 0.0, H, wall, core),
                    Contains("radius of particle 1 = 0 m must be finite and > 0"));
  CHECK_THROWS_WITH(voronoi_volume(one, r1, H, 0.0, wall, core), Contains("top platen z = 0 m must lie above"));
  CHECK_THROWS_WITH(voronoi_volume(one, r1, 0.0, H, RigidCylinder{R, 2}, core), Contains("wall sides = 2"));
  CHECK_THROWS_WITH(voronoi_volume({{0.0, 0.0, 0.05}}, r1, 0.0, H, wall, core),
                    Contains("particle 0 at (0, 0, 0.05) m lies outside the platens z = 0 .. 0.04 m"));
  CHECK_THROWS_WITH(voronoi_volume({{0.0, 0.021, 0.02}}, r1, 0.0, H, wall, core),
                    Contains("particle 0 at (0, 0.021, 0.02) m lies outside the rigid wall (radius 0.02 m)"));
  CHECK_THROWS_WITH(voronoi_volume(one, r1, 0.0, H, wall, CoreRegion{0.025, 0.01, 0.03}),
                    Contains("core radius = 0.025 m reaches outside the rigid wall"));
  CHECK_THROWS_WITH(voronoi_volume(one, r1, 0.0, H, wall, CoreRegion{0.01, 0.01, 0.05}),
                    Contains("core z = 0.01 .. 0.05 m must be an increasing range between the platens"));
  CHECK_THROWS_WITH(voronoi_volume({{0.015, 0.0, 0.02}}, r1, 0.0, H, wall, core),
                    Contains("no particle centre lies in the core (radius 0.01 m"));
  CHECK_THROWS_WITH(default_core_region(0.005, 0.0, H, 0.003),
                    Contains("specimen radius = 0.005 m must exceed 2 d_max = 0.006 m"));

  const auto hex = small_tube();
  const ContactSurface membrane{hex.mesh.triangles, hex.mesh.nodes, hex.ball_radius};
  const CoreRegion small{0.005, 0.01, 0.02};
  CHECK_THROWS_WITH(voronoi_volume({{0.0, 0.0, 0.01}, {0.0, 0.0145, 0.01}}, r2, 0.0, hex.height, membrane, small),
                    Contains("particle 1 at (0, 0.0145, 0.01) m lies outside the membrane's contact surface"));
  CHECK_THROWS_WITH(voronoi_volume(one, r1, 0.0, hex.height, membrane, CoreRegion{0.0145, 0.01, 0.02}),
                    Contains("core radius = 0.0145 m reaches outside the membrane's contact surface"));
  CHECK_THROWS_WITH(
      voronoi_volume(one, r1, 0.0, hex.height, ContactSurface{hex.mesh.triangles, hex.mesh.nodes, -1e-3}, small),
      Contains("membrane offset = -0.001 m must be finite and >= 0"));
  CHECK_THROWS_WITH(voronoi_volume(one, r1, 0.05, 0.06, membrane, small),
                    Contains("no membrane triangle lies between the platens"));
}
