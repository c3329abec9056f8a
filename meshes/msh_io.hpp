#pragma once
// gmsh .msh (format 4.1) write and read through the gmsh C++ API.
//
// Written layout: all triangles in the physical surface "membrane"; each node set as a
// physical curve of the mesh edges whose two nodes are in the set (a ring shows as a
// loop in gmsh, a band as its wireframe), plus point elements for any isolated node.
// Reading any triangulated surface .msh gives a SurfaceMesh: its 3-node triangles, the
// nodes they use (renumbered from 0 in tag order) and one node set per named physical
// group of points, curves or surfaces (the surface group "membrane" is not a node set).
#include <string>

#include "meshes/surface_mesh.hpp"

namespace flexmem::meshes {

// Writes to a temporary name beside `path`, then renames: no partial file on failure.
void write_msh(const SurfaceMesh& mesh, const std::string& path);

// Throws flexmem::Error for a missing/unreadable file or a file without 3-node triangles.
SurfaceMesh read_msh(const std::string& path);

}  // namespace flexmem::meshes
