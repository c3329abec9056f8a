// `flexmem mesh`: generate the cylinder membrane mesh, write .msh 4.1, print its report.
#include <cmath>
#include <cstdio>
#include <memory>

#include "apps/commands.hpp"
#include "meshes/hex_cylinder.hpp"
#include "meshes/mesh_report.hpp"
#include "meshes/msh_io.hpp"
#include "meshes/unstructured_cylinder.hpp"

namespace flexmem::apps {
namespace {

struct MeshOptions {
  meshes::CylinderSpec spec;
  double ball_radius = 0.0;
  std::string kind = "hex";
  double element_size = 0.0;
  std::string output = "cylinder.msh";
};

void print_report(const meshes::SurfaceMesh& mesh, double radius, double height) {
  const meshes::MeshReport r = meshes::make_mesh_report(mesh);
  const double cylinder_area = 2.0 * M_PI * radius * height;
  std::printf("nodes %d, edges %d, triangles %d, boundary edges %d\n", r.nodes, r.edges, r.triangles,
              r.boundary_edges);
  std::printf("edge length min %.6g m, mean %.6g m, max %.6g m\n", r.edge_min, r.edge_mean, r.edge_max);
  std::printf("minimum angle %.3f deg\n", r.min_angle_deg);
  std::printf("area %.8g m^2 vs 2 pi R H = %.8g m^2 (%+.4f %%)\n", r.area, cylinder_area,
              100.0 * (r.area / cylinder_area - 1.0));
}

void run(const MeshOptions& options) {
  meshes::CylinderSpec spec = options.spec;
  spec.kind = meshes::parse_mesh_kind(options.kind);
  if (options.ball_radius != 0.0) spec.ball_radius = options.ball_radius;
  if (options.element_size != 0.0) spec.element_size = options.element_size;
  if (spec.kind == meshes::MeshKind::hex) {
    const meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
    meshes::write_msh(hex.mesh, options.output);
    std::printf("hex cylinder written to %s\n", options.output.c_str());
    std::printf("balls per ring %d, rows %d (+%d beyond each platen)\n", hex.balls_per_ring, hex.rows,
                hex.extension_rows);
    std::printf("ball radius %.6g m (requested %.6g), ratio R/r %.4f (requested %.4f)\n", hex.ball_radius,
                meshes::requested_ball_radius(spec), hex.ratio, spec.radius / meshes::requested_ball_radius(spec));
    std::printf("height %.6g m (requested %.6g, %+.3f %%), extension %.6g m, row spacing %.6g m\n", hex.height,
                spec.height, 100.0 * (hex.height / spec.height - 1.0), hex.extension, hex.row_spacing);
    // The area report covers the whole surface, bands included.
    print_report(hex.mesh, hex.radius, hex.height + 2.0 * hex.extension);
  } else {
    const meshes::UnstructuredCylinder cyl = meshes::make_unstructured_cylinder(spec);
    meshes::write_msh(cyl.mesh, options.output);
    std::printf("unstructured cylinder written to %s (target element size %.6g m)\n", options.output.c_str(),
                cyl.element_size);
    print_report(cyl.mesh, cyl.radius, cyl.height + 2.0 * cyl.extension);
  }
}

}  // namespace

void add_mesh_command(CLI::App& app) {
  auto options = std::make_shared<MeshOptions>();
  CLI::App* cmd = app.add_subcommand("mesh", "Generate the cylinder membrane mesh (.msh 4.1) and print its report");
  cmd->add_option("--radius", options->spec.radius, "mid-surface radius R [m]")->capture_default_str();
  cmd->add_option("--height", options->spec.height, "height H between the platen rings [m]")->capture_default_str();
  auto* ratio = cmd->add_option("--ratio", options->spec.ratio, "radius ratio R/r")->capture_default_str();
  auto* ball = cmd->add_option("--ball-radius", options->ball_radius, "membrane ball radius r [m] (instead of --ratio)");
  ratio->excludes(ball);
  cmd->add_option("--kind", options->kind, "hex (bonded-ball lattice) or unstructured (gmsh)")
      ->check(CLI::IsMember({"hex", "unstructured"}))
      ->capture_default_str();
  cmd->add_option("--extension", options->spec.extension, "membrane length beyond each platen [m]")
      ->capture_default_str();
  cmd->add_option("--element-size", options->element_size, "target element size, unstructured only [m] (default 2 r)");
  cmd->add_option("--output,-o", options->output, "output .msh file")->capture_default_str();
  cmd->callback([options] { run(*options); });
}

}  // namespace flexmem::apps
