#pragma once
// What a membrane mesh actually is, measured from its nodes: ring levels, radius,
// perimeter, height; the per-node cylindrical frames both membrane models use; and the
// ring-averaged displacement profile.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "meshes/surface_mesh.hpp"

namespace flexmem::meshes {

struct CylinderGeometry {
  double node_radius = 0.0;       // m, mean distance of the nodes from the z axis (polygon circumradius)
  double perimeter_radius = 0.0;  // m, mean end-ring polygon perimeter / 2 pi (what carries axial load)
  double height = 0.0;            // m, mean z(top_ring) - mean z(bottom_ring)
  double bottom_z = 0.0;          // m
  double mean_edge = 0.0;         // m
  std::vector<int> bottom_ring, top_ring;
};

// Throws flexmem::Error (naming `what`) unless the mesh has node sets bottom_ring and top_ring,
// every node lies within 2 % of the mean radius from the z axis, and the rings are flat.
CylinderGeometry measure_cylinder(const meshes::SurfaceMesh& mesh, const std::string& what);

// Frames (columns e_r, e_theta, e_z) of the smooth cylinder the mesh discretises.
std::vector<Eigen::Matrix3d> cylindrical_frames(const meshes::SurfaceMesh& mesh);

struct RingProfile {
  std::vector<double> z, u_r, u_z;  // m, one row per node level (hex) or height bin (unstructured)
};

// Averages radial and axial displacement over nodes at equal height (levels closer than
// 1e-6 H merge); meshes without rings (more levels than a quarter of the nodes) use bins
// one mean edge length wide.
RingProfile ring_profile(const meshes::SurfaceMesh& mesh, const CylinderGeometry& geometry,
                         const std::vector<Eigen::Vector3d>& displacements);

double mean_axial_displacement(const std::vector<int>& nodes, const std::vector<Eigen::Vector3d>& displacements);

}  // namespace flexmem::meshes
