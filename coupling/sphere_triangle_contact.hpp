#pragma once
// Sphere-triangle contact geometry for the FEM membrane (issue: DEM-FEM coupling):
// closest point on a triangle (face, edge or vertex), one contact per touched feature,
// and the transfer of a contact force to the triangle's three nodes by barycentric weights.
#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "meshes/surface_mesh.hpp"

namespace flexmem::coupling {

// Which feature of a triangle holds the closest point.
enum class TriangleFeature { face, edge, vertex };

struct ClosestPoint {
  Eigen::Vector3d point;               // on the triangle
  Eigen::Vector3d barycentric;         // weights of the triangle's nodes 0, 1, 2 (sum 1, >= 0)
  TriangleFeature feature = TriangleFeature::face;
  std::array<int, 2> local_nodes{-1, -1};  // edge: its two local nodes; vertex: [0] is the node
};

// Closest point of triangle (a, b, c) to p, classified by Voronoi region.
ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct SphereTriangleContact {
  int triangle = -1;
  Eigen::Vector3d point;        // contact point on the (offset) membrane surface
  Eigen::Vector3d normal;       // unit, from the surface towards the sphere centre
  Eigen::Vector3d barycentric;  // weights of triangle nodes
  double overlap = 0.0;         // m, radius + surface_offset - distance (> 0)
  TriangleFeature feature = TriangleFeature::face;
};

// How many triangles meet at each node and along each edge: a closest point on an edge
// or vertex is a true local minimum of the distance (a contact) only when every triangle
// that shares the feature finds it as its own closest point.
struct SurfaceTopology {
  std::vector<int> triangles_at_node;
  std::vector<meshes::Edge> edges;  // sorted, as meshes::unique_edges
  int triangles_at_edge(int a, int b) const;  // 0 when (a, b) is not an edge
};
SurfaceTopology make_surface_topology(const meshes::SurfaceMesh& mesh);

// Contacts of one sphere with the candidate triangles (node positions in `nodes`; the
// candidates must include every triangle within reach), each feature counted once:
// every face whose interior is closest, an edge only if all its triangles agree it is
// their closest feature (one contact for the two), a vertex likewise (one for k).
// `surface_offset` (m) thickens the surface towards the sphere (t/2).
std::vector<SphereTriangleContact> sphere_triangle_contacts(const Eigen::Vector3d& centre, double radius,
                                                            double surface_offset,
                                                            std::span<const Eigen::Vector3d> nodes,
                                                            std::span<const std::array<int, 3>> triangles,
                                                            const SurfaceTopology& topology,
                                                            std::span<const int> candidates);

// Working memory of the call below, kept by the caller so that the time loop does not allocate.
struct SphereTriangleScratch {
  struct Feature {  // an edge or vertex hit keyed by its global nodes (vertex: {v, -1})
    std::array<int, 2> key;
    SphereTriangleContact contact;
    int reports;  // how many candidate triangles found it
  };
  std::vector<Feature> features;
};

// The same contacts, written into `out` (cleared first).
void sphere_triangle_contacts(const Eigen::Vector3d& centre, double radius, double surface_offset,
                              std::span<const Eigen::Vector3d> nodes, std::span<const std::array<int, 3>> triangles,
                              const SurfaceTopology& topology, std::span<const int> candidates,
                              std::vector<SphereTriangleContact>& out, SphereTriangleScratch& scratch);

// Forces on the triangle's nodes for force `force_on_sphere` acting on the sphere at the
// contact: node k gets -w_k F, so the total and the moment about any point are exactly
// opposite to those on the sphere (the contact point lies in the triangle).
std::array<Eigen::Vector3d, 3> node_reactions(const Eigen::Vector3d& barycentric, const Eigen::Vector3d& force_on_sphere);

}  // namespace flexmem::coupling
