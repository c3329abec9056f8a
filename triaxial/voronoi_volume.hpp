#pragma once
// Specimen volume and core porosity from Voronoi cells (the paper's third volume method, Sec. 5.3,
// after Eq. 28 and Eq. 29): every specimen particle gets the radical (Laguerre) Voronoi cell of its
// sphere, bounded by the platens z = bottom_z, z = top_z and a lateral closure. Radical cells
// never cut a sphere that overlaps no other, so each particle's solid lies in its own cell; for
// equal radii they are the ordinary Voronoi cells.
//
// The cells tile the closed container, so `total` equals the container volume (the polygonal
// wall, or the contact surface between the platens: then the same as Eq. 28's divergence volume
// for the same offset): it depends on where the boundary is. The core porosity does not: it only
// uses the cells of particles whose centres lie in a core cylinder well inside the specimen,
// which in a dense packing the boundary never reaches.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace flexmem::triaxial {

// Rigid wall: the cylinder of `radius` around the z axis, modelled by the circumscribed regular
// polygon of `sides` tangent planes (one at angle 0). Its cross-section exceeds pi R^2 by the
// factor sides tan(pi / sides) / pi = 1 + pi^2 / (3 sides^2) + ...: 2.0e-7 for the default, the
// same for every R (so it cancels in V / V0). Cells at the wall cost about one cut per side.
struct RigidCylinder {
  double radius = 0.0;  // m
  int sides = 4096;
};

// Membrane: the lateral surface given by its nodes (ball centres) and triangles (normals, by the
// right-hand rule, pointing out of the specimen), closed between the platens; it may extend beyond
// them. The contact surface is the node surface with every node moved `offset` inwards along its
// area-weighted normal (offset_surface in specimen_volume.hpp, the surface Eq. 28 integrates), and
// each cell keeps exactly its part inside the contact surface's planar facets, convex or not.
// Views: they must outlive the call.
struct ContactSurface {
  const std::vector<std::array<int, 3>>& triangles;
  const std::vector<Eigen::Vector3d>& nodes;
  double offset = 0.0;  // m, >= 0 (the membrane ball radius for a bonded-ball membrane)
};

// The region whose Voronoi porosity is reported: a cylinder around the z axis. The default (radius
// 0) is no core: the porosity comes back NaN.
struct CoreRegion {
  double radius = 0.0;  // m
  double z_lo = 0.0;    // m
  double z_hi = 0.0;    // m
  bool defined() const { return radius != 0.0; }
};

// Default core: radius R - 2 d_max between a quarter and three quarters of the height, so that
// in a dense packing no cell in it reaches the lateral boundary or a platen. Throws flexmem::Error unless R > 2 d_max
// and top_z > bottom_z.
CoreRegion default_core_region(double specimen_radius, double bottom_z, double top_z, double max_diameter);

struct VoronoiVolume {
  double total = 0.0;                // m^3, sum of all cells = volume of the closed container
  std::vector<double> cell_volumes;  // m^3 per particle in input order; empty unless asked for
  int core_particles = 0;            // particles whose centres lie in the core
  double core_solid = 0.0;           // m^3, their sphere volumes (4/3) pi r^3
  double core_cells = 0.0;           // m^3, their cell volumes
  double core_porosity = 0.0;        // 1 - core_solid / core_cells
};

// Radical Voronoi tessellation of the spheres (centres, radii) between the platens, closed
// laterally by the rigid wall or the membrane's contact surface. Throws flexmem::Error for
// mismatched sizes, a non-positive radius, a centre outside the container, a core region
// outside the specimen (beyond the platens or the lateral closure) or one holding no centre.
// `threads` share the cells; the result does not depend on their number, bit for bit.
// Without cell volumes only the core's cells are computed, and `total` is the container's volume
// that the cells sum to (to rounding): the rigid wall's prism, sides R^2 tan(pi / sides) H, or the
// Eq. 28 divergence volume of the contact surface between the platens (specimen_volume).
VoronoiVolume voronoi_volume(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                             double bottom_z, double top_z, const RigidCylinder& wall, const CoreRegion& core,
                             bool with_cell_volumes = false, int threads = 1);
VoronoiVolume voronoi_volume(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                             double bottom_z, double top_z, const ContactSurface& membrane, const CoreRegion& core,
                             bool with_cell_volumes = false, int threads = 1);

}  // namespace flexmem::triaxial
