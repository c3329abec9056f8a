// gmsh .msh 4.1 round trip and the unstructured cylinder.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.hpp"
#include "meshes/hex_cylinder.hpp"
#include "meshes/mesh_report.hpp"
#include "meshes/msh_io.hpp"
#include "meshes/unstructured_cylinder.hpp"

using namespace flexmem::meshes;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / ("flexmem-test-" + std::to_string(std::random_device{}()));
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("msh round trip preserves nodes, triangles and node sets", "[meshes][msh]") {
  CylinderSpec spec;
  spec.ratio = 10.0;
  spec.extension = 0.004;
  const HexCylinder hex = make_hex_cylinder(spec);
  const fs::path dir = scratch_dir();
  const std::string file = (dir / "hex.msh").string();
  write_msh(hex.mesh, file);
  const SurfaceMesh back = read_msh(file);
  REQUIRE(back.nodes.size() == hex.mesh.nodes.size());
  for (std::size_t i = 0; i < back.nodes.size(); ++i) CHECK((back.nodes[i] - hex.mesh.nodes[i]).norm() < 1e-15);
  CHECK(back.triangles == hex.mesh.triangles);
  CHECK(back.node_sets == hex.mesh.node_sets);
  // The file says it is format 4.1.
  std::ifstream stream(file);
  std::string line;
  std::getline(stream, line);
  std::getline(stream, line);
  CHECK(line.rfind("4.1", 0) == 0);
  fs::remove_all(dir);
}

TEST_CASE("unstructured cylinder: nodes on the surface, rings at the platens, faceted area", "[meshes][msh]") {
  CylinderSpec spec;
  spec.kind = MeshKind::unstructured;
  spec.height = 0.05;
  spec.extension = 0.005;
  spec.element_size = 0.005;
  const UnstructuredCylinder cyl = make_unstructured_cylinder(spec);
  const SurfaceMesh& mesh = cyl.mesh;
  for (const auto& p : mesh.nodes) CHECK(std::hypot(p.x(), p.y()) == Approx(spec.radius).epsilon(1e-9));
  for (int v : mesh.node_sets.at("bottom_ring")) CHECK(mesh.nodes[v].z() == Approx(0.0).margin(1e-12));
  for (int v : mesh.node_sets.at("top_ring")) CHECK(mesh.nodes[v].z() == Approx(spec.height).epsilon(1e-12));
  for (int v : mesh.node_sets.at("top_band")) CHECK(mesh.nodes[v].z() >= spec.height - 1e-12);
  const auto edges = unique_edges(mesh);
  CHECK(static_cast<long>(mesh.nodes.size()) - static_cast<long>(edges.size()) +
            static_cast<long>(mesh.triangles.size()) == 0);
  for (const Edge& e : edges) {
    if (!e.on_boundary()) continue;  // boundary only at the two ends: the OCC seam is closed
    const double z = mesh.nodes[e.nodes[0]].z();
    CHECK((std::abs(z + spec.extension) < 1e-12 || std::abs(z - spec.height - spec.extension) < 1e-12));
  }
  // A flat triangle with edges <= s inscribed in a cylinder loses at most a relative
  // area of about (s / R)^2 / 24 per chord direction; bound generously by (s_max/R)^2 / 6.
  const MeshReport report = make_mesh_report(mesh);
  const double exact = 2.0 * M_PI * spec.radius * (spec.height + 2.0 * spec.extension);
  const double bound = std::pow(report.edge_max / spec.radius, 2) / 6.0;
  CHECK(report.area <= exact);
  CHECK(report.area >= exact * (1.0 - bound));
  CHECK(report.min_angle_deg > 20.0);
}

TEST_CASE("msh errors: missing file, no triangles, unwritable path leaves nothing", "[meshes][msh]") {
  const fs::path dir = scratch_dir();
  CHECK_THROWS_WITH(read_msh((dir / "missing.msh").string()), Catch::Contains("no such file"));

  const fs::path points = dir / "points.msh";
  std::ofstream(points) << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n0 1 0 1\n1\n0 0 0\n$EndNodes\n";
  CHECK_THROWS_WITH(read_msh(points.string()), Catch::Contains("no 3-node triangles"));

  CylinderSpec spec;
  spec.ratio = 10.0;
  const HexCylinder hex = make_hex_cylinder(spec);
  CHECK_THROWS_WITH(write_msh(hex.mesh, (dir / "no-such-folder" / "x.msh").string()), Catch::Contains("does not exist"));
  // Nothing but the two files this test made is left in the folder.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  CHECK(files == 1);
  fs::remove_all(dir);
}
