#include "meshes/cylinder_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace flexmem::meshes {
namespace {

const std::vector<int>& require_set(const meshes::SurfaceMesh& mesh, const std::string& name, const std::string& what) {
  const auto it = mesh.node_sets.find(name);
  if (it == mesh.node_sets.end() || it->second.empty()) {
    throw Error(what + ": node set '" + name + "' is missing (a cylinder membrane needs 'bottom_ring' and 'top_ring')");
  }
  return it->second;
}

double radial(const Eigen::Vector3d& x) { return std::hypot(x.x(), x.y()); }

double ring_perimeter(const meshes::SurfaceMesh& mesh, const std::vector<meshes::Edge>& edges,
                      const std::vector<int>& ring) {
  std::vector<char> in(mesh.nodes.size(), 0);
  for (int v : ring) in[v] = 1;
  double perimeter = 0.0;
  for (const meshes::Edge& e : edges)
    if (in[e.nodes[0]] && in[e.nodes[1]]) perimeter += (mesh.nodes[e.nodes[1]] - mesh.nodes[e.nodes[0]]).norm();
  return perimeter;
}

}  // namespace

CylinderGeometry measure_cylinder(const meshes::SurfaceMesh& mesh, const std::string& what) {
  meshes::check_mesh(mesh, what);
  CylinderGeometry g;
  g.bottom_ring = require_set(mesh, "bottom_ring", what);
  g.top_ring = require_set(mesh, "top_ring", what);
  double sum = 0.0;
  for (const auto& x : mesh.nodes) sum += radial(x);
  g.node_radius = sum / static_cast<double>(mesh.nodes.size());
  if (!(g.node_radius > 0.0)) throw Error(what + ": the nodes lie on the z axis; not a cylinder about z");
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const double dev = radial(mesh.nodes[i]) / g.node_radius - 1.0;
    if (std::abs(dev) > 0.02) {
      std::ostringstream msg;
      msg << what << ": node " << i << " is at radius " << radial(mesh.nodes[i]) << " m, " << 100.0 * dev
          << " % from the mean radius " << g.node_radius << " m; not a cylinder about the z axis (allowed +-2 %)";
      throw Error(msg.str());
    }
  }
  auto mean_z = [&](const std::vector<int>& set, double& spread) {
    double s = 0.0, lo = 1e300, hi = -1e300;
    for (int v : set) {
      s += mesh.nodes[v].z();
      lo = std::min(lo, mesh.nodes[v].z());
      hi = std::max(hi, mesh.nodes[v].z());
    }
    spread = hi - lo;
    return s / static_cast<double>(set.size());
  };
  double sb = 0.0, st = 0.0;
  g.bottom_z = mean_z(g.bottom_ring, sb);
  g.height = mean_z(g.top_ring, st) - g.bottom_z;
  if (!(g.height > 0.0)) throw Error(what + ": top_ring is not above bottom_ring along z");
  if (sb > 1e-6 * g.height || st > 1e-6 * g.height) throw Error(what + ": bottom_ring/top_ring nodes are not at one height");
  const auto edges = meshes::unique_edges(mesh);
  g.perimeter_radius =
      0.5 * (ring_perimeter(mesh, edges, g.bottom_ring) + ring_perimeter(mesh, edges, g.top_ring)) / (2.0 * M_PI);
  if (!(g.perimeter_radius > 0.0)) throw Error(what + ": the end rings have no edges along them");
  double total = 0.0;
  for (const auto& e : edges) total += (mesh.nodes[e.nodes[1]] - mesh.nodes[e.nodes[0]]).norm();
  g.mean_edge = total / static_cast<double>(edges.size());
  return g;
}

std::vector<Eigen::Matrix3d> cylindrical_frames(const meshes::SurfaceMesh& mesh) {
  std::vector<Eigen::Matrix3d> frames(mesh.nodes.size());
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const double theta = std::atan2(mesh.nodes[i].y(), mesh.nodes[i].x());
    frames[i] << std::cos(theta), -std::sin(theta), 0.0, std::sin(theta), std::cos(theta), 0.0, 0.0, 0.0, 1.0;
  }
  return frames;
}

RingProfile ring_profile(const meshes::SurfaceMesh& mesh, const CylinderGeometry& g,
                         const std::vector<Eigen::Vector3d>& u) {
  const int n = static_cast<int>(mesh.nodes.size());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return mesh.nodes[a].z() < mesh.nodes[b].z(); });
  std::vector<int> level(n, 0);
  int levels = 0;
  for (int k = 0; k < n; ++k) {
    if (k > 0 && mesh.nodes[order[k]].z() - mesh.nodes[order[k - 1]].z() > 1e-6 * g.height) ++levels;
    level[order[k]] = levels;
  }
  ++levels;
  if (levels > n / 4) {  // no rings: bin by height
    const double zmin = mesh.nodes[order.front()].z();
    const double width = g.mean_edge;
    levels = static_cast<int>((mesh.nodes[order.back()].z() - zmin) / width) + 1;
    for (int i = 0; i < n; ++i) level[i] = std::min(levels - 1, static_cast<int>((mesh.nodes[i].z() - zmin) / width));
  }
  std::vector<double> z(levels, 0.0), ur(levels, 0.0), uz(levels, 0.0), count(levels, 0.0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& x = mesh.nodes[i];
    const double r = std::hypot(x.x(), x.y());
    const int l = level[i];
    z[l] += x.z();
    ur[l] += (x.x() * u[i].x() + x.y() * u[i].y()) / r;
    uz[l] += u[i].z();
    count[l] += 1.0;
  }
  RingProfile p;
  for (int l = 0; l < levels; ++l) {
    if (count[l] == 0.0) continue;
    p.z.push_back(z[l] / count[l]);
    p.u_r.push_back(ur[l] / count[l]);
    p.u_z.push_back(uz[l] / count[l]);
  }
  return p;
}

double mean_axial_displacement(const std::vector<int>& nodes, const std::vector<Eigen::Vector3d>& u) {
  double s = 0.0;
  for (int v : nodes) s += u[v].z();
  return s / static_cast<double>(nodes.size());
}

}  // namespace flexmem::meshes
