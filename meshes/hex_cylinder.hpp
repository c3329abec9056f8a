#pragma once
// Hexagonal-lattice cylinder: rows of N balls around the circumference, alternate
// rows shifted by half a spacing, every triangle equilateral (all edges = 2 r_actual).
//
// Geometry: axis along z; the bottom platen ring at z = 0, the top ring at z = height;
// extension rows lie below 0 and above height. Triangles are numbered so that their
// normals (right-hand rule) point away from the axis.
//
// Node sets: "bottom_ring", "top_ring" (rows at the platen levels), "bottom_end",
// "top_end" (first and last rows; equal to the rings without extension) and, with
// extension, "bottom_band" (every node with z <= 0) and "top_band" (z >= height).
#include "meshes/cylinder_spec.hpp"
#include "meshes/surface_mesh.hpp"

namespace flexmem::meshes {

struct HexCylinder {
  SurfaceMesh mesh;
  int balls_per_ring = 0;    // N
  int rows = 0;              // rows between (and including) the two platen rings
  int extension_rows = 0;    // rows added beyond each platen
  double radius = 0.0;       // m, R (exact, as requested)
  double ball_radius = 0.0;  // m, actual r = half the bond length
  double ratio = 0.0;        // actual R / r
  double height = 0.0;       // m, actual distance between the platen rings
  double extension = 0.0;    // m, actual extension beyond each platen
  double row_spacing = 0.0;  // m, axial distance between rows
};

// Throws flexmem::Error for invalid sizes or fewer than 6 balls per ring.
HexCylinder make_hex_cylinder(const CylinderSpec& spec);

}  // namespace flexmem::meshes
