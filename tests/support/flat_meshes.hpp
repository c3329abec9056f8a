#pragma once
// Flat triangulated test surfaces in z = 0 shared by the coupling and FEM tests.
#include <cmath>
#include <vector>

#include "meshes/surface_mesh.hpp"

namespace flexmem::testing {

// Rectangle [0, L] x [0, W] in z = 0, nx x ny cells each split into two triangles along the
// diagonal from (i, j) to (i + 1, j + 1). Nodes (i, j) have id j * (nx + 1) + i.
inline meshes::SurfaceMesh flat_rectangle(double L, double W, int nx, int ny) {
  meshes::SurfaceMesh mesh;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.nodes.emplace_back(L * i / nx, W * j / ny, 0.0);
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

// Triangular lattice (spacing a), rows alternately shifted by a/2: every interior vertex is
// shared by 6 triangles. Nodes (i, j) have id j * columns + i.
inline meshes::SurfaceMesh flat_lattice(int columns, int rows, double a) {
  meshes::SurfaceMesh mesh;
  const double h = a * std::sqrt(3.0) / 2.0;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) mesh.nodes.emplace_back((i + 0.5 * (j % 2)) * a, j * h, 0.0);
  auto id = [columns](int i, int j) { return j * columns + i; };
  for (int j = 0; j + 1 < rows; ++j) {
    for (int i = 0; i + 1 < columns; ++i) {
      if (j % 2 == 0) {
        mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        mesh.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      }
    }
  }
  return mesh;
}

// The triangles of `lattice` whose three nodes lie within `radius` of `centre` (in the
// plane), renumbered; the nodes on its boundary edges go to node set "boundary".
inline meshes::SurfaceMesh flat_disk(const meshes::SurfaceMesh& lattice, const Eigen::Vector3d& centre, double radius) {
  std::vector<int> index(lattice.nodes.size(), -1);
  meshes::SurfaceMesh disk;
  for (const auto& t : lattice.triangles) {
    bool inside = true;
    for (int v : t) inside = inside && (lattice.nodes[v] - centre).norm() <= radius;
    if (!inside) continue;
    std::array<int, 3> renumbered;
    for (int k = 0; k < 3; ++k) {
      if (index[t[k]] < 0) {
        index[t[k]] = static_cast<int>(disk.nodes.size());
        disk.nodes.push_back(lattice.nodes[t[k]] - centre);
      }
      renumbered[k] = index[t[k]];
    }
    disk.triangles.push_back(renumbered);
  }
  auto& boundary = disk.node_sets["boundary"];
  for (const auto& e : meshes::unique_edges(disk)) {
    if (!e.on_boundary()) continue;
    boundary.push_back(e.nodes[0]);
    boundary.push_back(e.nodes[1]);
  }
  std::sort(boundary.begin(), boundary.end());
  boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
  return disk;
}

}  // namespace flexmem::testing
