#pragma once
// A triangulated surface: the one mesh both membrane models are built on
// (nodes = ball centres, edges = bonds, triangles = elements).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <map>
#include <string>
#include <vector>

namespace flexmem::meshes {

struct SurfaceMesh {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<std::array<int, 3>> triangles;
  // Named node sets (gmsh physical groups of points), e.g. "bottom_ring", "top_band".
  std::map<std::string, std::vector<int>> node_sets;
};

// A unique mesh edge with its one (boundary) or two (interior) triangles.
struct Edge {
  std::array<int, 2> nodes;      // nodes[0] < nodes[1]
  std::array<int, 2> triangles;  // triangles[1] == -1 on a boundary edge
  bool on_boundary() const { return triangles[1] < 0; }
};

// Unique edges, sorted by (nodes[0], nodes[1]). Throws flexmem::Error on a
// non-manifold edge (shared by more than two triangles).
std::vector<Edge> unique_edges(const SurfaceMesh& mesh);

// adjacency[i] = sorted neighbours of node i along edges.
std::vector<std::vector<int>> node_adjacency(const SurfaceMesh& mesh);

// Area of one triangle and of the whole surface.
double triangle_area(const SurfaceMesh& mesh, int triangle);
double total_area(const SurfaceMesh& mesh);

// Throws flexmem::Error unless every triangle references existing, distinct nodes
// and every node set references existing nodes; `what` names the mesh in the message.
void check_mesh(const SurfaceMesh& mesh, const std::string& what);

}  // namespace flexmem::meshes
