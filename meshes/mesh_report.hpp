#pragma once
// Quality figures of a surface mesh, for the `flexmem mesh` report and for tests.
#include <string>

#include "meshes/surface_mesh.hpp"

namespace flexmem::meshes {

struct MeshReport {
  int nodes = 0, edges = 0, triangles = 0, boundary_edges = 0;
  double edge_min = 0, edge_mean = 0, edge_max = 0;  // m
  double min_angle_deg = 0;                           // smallest triangle angle
  double area = 0;                                    // m^2, sum of flat triangles
};

MeshReport make_mesh_report(const SurfaceMesh& mesh);

}  // namespace flexmem::meshes
