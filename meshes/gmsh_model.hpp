#pragma once
// Conversion between the current gmsh model and a SurfaceMesh (needs a GmshSession).
#include <string>

#include "meshes/surface_mesh.hpp"

namespace flexmem::meshes {

// The model's 3-node triangles, their nodes and its named physical groups as node sets.
// `what` names the source in error messages.
SurfaceMesh surface_mesh_from_gmsh_model(const std::string& what);

// Replaces the current gmsh model by `mesh` as described in msh_io.hpp.
void surface_mesh_to_gmsh_model(const SurfaceMesh& mesh);

}  // namespace flexmem::meshes
