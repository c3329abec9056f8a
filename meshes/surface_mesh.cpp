#include "meshes/surface_mesh.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"

namespace flexmem::meshes {

std::vector<Edge> unique_edges(const SurfaceMesh& mesh) {
  struct HalfEdge {
    int a, b, triangle;
  };
  std::vector<HalfEdge> half;
  half.reserve(3 * mesh.triangles.size());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k], b = tri[(k + 1) % 3];
      half.push_back({std::min(a, b), std::max(a, b), t});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.triangle < y.triangle);
  });
  std::vector<Edge> edges;
  edges.reserve(half.size() / 2 + 1);
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].a == half[i].a && half[j].b == half[i].b) ++j;
    if (j - i > 2) {
      throw Error("mesh is not a manifold surface: edge (" + std::to_string(half[i].a) + ", " +
                  std::to_string(half[i].b) + ") is shared by " + std::to_string(j - i) + " triangles");
    }
    edges.push_back({{half[i].a, half[i].b}, {half[i].triangle, j - i == 2 ? half[i + 1].triangle : -1}});
    i = j;
  }
  return edges;
}

std::vector<std::vector<int>> node_adjacency(const SurfaceMesh& mesh) {
  std::vector<std::vector<int>> adjacency(mesh.nodes.size());
  for (const Edge& e : unique_edges(mesh)) {
    adjacency[e.nodes[0]].push_back(e.nodes[1]);
    adjacency[e.nodes[1]].push_back(e.nodes[0]);
  }
  for (auto& list : adjacency) std::sort(list.begin(), list.end());
  return adjacency;
}

double triangle_area(const SurfaceMesh& mesh, int triangle) {
  const auto& t = mesh.triangles[triangle];
  const Eigen::Vector3d& a = mesh.nodes[t[0]];
  return 0.5 * (mesh.nodes[t[1]] - a).cross(mesh.nodes[t[2]] - a).norm();
}

double total_area(const SurfaceMesh& mesh) {
  double area = 0.0;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) area += triangle_area(mesh, t);
  return area;
}

void check_mesh(const SurfaceMesh& mesh, const std::string& what) {
  const int n = static_cast<int>(mesh.nodes.size());
  if (mesh.triangles.empty()) throw Error(what + ": the mesh has no triangles");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int v : tri) {
      if (v < 0 || v >= n) {
        throw Error(what + ": triangle " + std::to_string(t) + " references node " + std::to_string(v) +
                    ", outside 0.." + std::to_string(n - 1));
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      throw Error(what + ": triangle " + std::to_string(t) + " repeats a node");
    }
  }
  for (const auto& [name, set] : mesh.node_sets) {
    for (int v : set) {
      if (v < 0 || v >= n) throw Error(what + ": node set '" + name + "' references missing node " + std::to_string(v));
    }
  }
}

}  // namespace flexmem::meshes
