#include "coupling/sphere_triangle_contact.hpp"

#include <algorithm>
#include <cmath>

namespace flexmem::coupling {

ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Voronoi-region tests on the barycentric coordinates of the projection (signs of dot products).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  auto vertex = [](const Eigen::Vector3d& q, int k) {
    ClosestPoint r{q, Eigen::Vector3d::Zero(), TriangleFeature::vertex, {k, -1}};
    r.barycentric[k] = 1.0;
    return r;
  };
  auto edge = [](const Eigen::Vector3d& q, int k0, int k1, double t) {
    ClosestPoint r{q, Eigen::Vector3d::Zero(), TriangleFeature::edge, {k0, k1}};
    r.barycentric[k0] = 1.0 - t;
    r.barycentric[k1] = t;
    return r;
  };
  if (d1 <= 0.0 && d2 <= 0.0) return vertex(a, 0);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return vertex(b, 1);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    return edge(a + t * ab, 0, 1, t);
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return vertex(c, 2);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    return edge(a + t * ac, 0, 2, t);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return edge(b + t * (c - b), 1, 2, t);
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator, w = vc * denominator;
  return {a + v * ab + w * ac, Eigen::Vector3d(1.0 - v - w, v, w), TriangleFeature::face, {-1, -1}};
}

int SurfaceTopology::triangles_at_edge(int a, int b) const {
  const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
  const auto it = std::lower_bound(edges.begin(), edges.end(), key,
                                   [](const meshes::Edge& e, const std::array<int, 2>& k) { return e.nodes < k; });
  if (it == edges.end() || it->nodes != key) return 0;
  return it->on_boundary() ? 1 : 2;
}

SurfaceTopology make_surface_topology(const meshes::SurfaceMesh& mesh) {
  SurfaceTopology topology;
  topology.triangles_at_node.assign(mesh.nodes.size(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) ++topology.triangles_at_node[v];
  topology.edges = meshes::unique_edges(mesh);
  return topology;
}

std::vector<SphereTriangleContact> sphere_triangle_contacts(const Eigen::Vector3d& centre, double radius,
                                                            double surface_offset,
                                                            std::span<const Eigen::Vector3d> nodes,
                                                            std::span<const std::array<int, 3>> triangles,
                                                            const SurfaceTopology& topology,
                                                            std::span<const int> candidates) {
  std::vector<SphereTriangleContact> out;
  SphereTriangleScratch scratch;
  sphere_triangle_contacts(centre, radius, surface_offset, nodes, triangles, topology, candidates, out, scratch);
  return out;
}

void sphere_triangle_contacts(const Eigen::Vector3d& centre, double radius, double surface_offset,
                              std::span<const Eigen::Vector3d> nodes, std::span<const std::array<int, 3>> triangles,
                              const SurfaceTopology& topology, std::span<const int> candidates,
                              std::vector<SphereTriangleContact>& out, SphereTriangleScratch& scratch) {
  using Feature = SphereTriangleScratch::Feature;
  const double reach = radius + surface_offset;
  out.clear();
  // Edge and vertex hits with how many candidate triangles reported them (a handful per
  // sphere: a flat list, searched linearly).
  std::vector<Feature>& features = scratch.features;
  features.clear();
  for (int t : candidates) {
    const auto& tri = triangles[t];
    const ClosestPoint q = closest_point_on_triangle(centre, nodes[tri[0]], nodes[tri[1]], nodes[tri[2]]);
    const Eigen::Vector3d gap = centre - q.point;
    const double distance = gap.norm();
    if (distance >= reach || distance == 0.0) continue;
    SphereTriangleContact c{t, q.point, gap / distance, q.barycentric, reach - distance, q.feature};
    c.point = q.point + surface_offset * c.normal;
    if (q.feature == TriangleFeature::face) {
      out.push_back(c);
      continue;
    }
    std::array<int, 2> key{tri[q.local_nodes[0]], -1};
    if (q.feature == TriangleFeature::edge) {
      const int other = tri[q.local_nodes[1]];
      key = {std::min(key[0], other), std::max(key[0], other)};
    }
    auto it = std::find_if(features.begin(), features.end(), [&](const Feature& f) { return f.key == key; });
    if (it == features.end()) {
      features.push_back({key, c, 1});  // the first triangle to report it supplies the contact
    } else {
      ++it->reports;
    }
  }
  std::sort(features.begin(), features.end(), [](const Feature& a, const Feature& b) { return a.key < b.key; });
  for (const Feature& f : features) {
    const int sharing = f.key[1] < 0 ? topology.triangles_at_node[f.key[0]] : topology.triangles_at_edge(f.key[0], f.key[1]);
    if (f.reports == sharing) out.push_back(f.contact);
  }
}

std::array<Eigen::Vector3d, 3> node_reactions(const Eigen::Vector3d& barycentric,
                                              const Eigen::Vector3d& force_on_sphere) {
  return {-barycentric[0] * force_on_sphere, -barycentric[1] * force_on_sphere, -barycentric[2] * force_on_sphere};
}

}  // namespace flexmem::coupling
