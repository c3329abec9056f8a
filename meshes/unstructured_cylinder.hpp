#pragma once
// Unstructured cylinder surface meshed by gmsh (OpenCASCADE) from meshes/cylinder.geo,
// for FEM tests on irregular triangles. Same axis, rings and node-set names as the hex
// cylinder (bands are the surfaces beyond the platens, rings included).
#include "meshes/cylinder_spec.hpp"
#include "meshes/surface_mesh.hpp"

namespace flexmem::meshes {

struct UnstructuredCylinder {
  SurfaceMesh mesh;
  double radius = 0.0;        // m, as requested (nodes lie on the cylinder)
  double height = 0.0;        // m, as requested (rings are exactly at z = 0 and z = height)
  double extension = 0.0;     // m
  double element_size = 0.0;  // m, target edge length given to gmsh
};

UnstructuredCylinder make_unstructured_cylinder(const CylinderSpec& spec);

}  // namespace flexmem::meshes
