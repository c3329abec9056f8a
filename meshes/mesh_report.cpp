#include "meshes/mesh_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexmem::meshes {

MeshReport make_mesh_report(const SurfaceMesh& mesh) {
  MeshReport report;
  const std::vector<Edge> edges = unique_edges(mesh);
  report.nodes = static_cast<int>(mesh.nodes.size());
  report.edges = static_cast<int>(edges.size());
  report.triangles = static_cast<int>(mesh.triangles.size());
  report.edge_min = std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (const Edge& e : edges) {
    const double length = (mesh.nodes[e.nodes[1]] - mesh.nodes[e.nodes[0]]).norm();
    report.edge_min = std::min(report.edge_min, length);
    report.edge_max = std::max(report.edge_max, length);
    sum += length;
    if (e.on_boundary()) ++report.boundary_edges;
  }
  report.edge_mean = edges.empty() ? 0.0 : sum / static_cast<double>(edges.size());
  report.min_angle_deg = 180.0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = mesh.nodes[t[(k + 1) % 3]] - mesh.nodes[t[k]];
      const Eigen::Vector3d v = mesh.nodes[t[(k + 2) % 3]] - mesh.nodes[t[k]];
      const double angle = std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
      report.min_angle_deg = std::min(report.min_angle_deg, angle);
    }
  }
  report.area = total_area(mesh);
  return report;
}

}  // namespace flexmem::meshes
