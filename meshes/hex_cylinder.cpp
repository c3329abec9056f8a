#include "meshes/hex_cylinder.hpp"

#include <cmath>

#include "core/error.hpp"

namespace flexmem::meshes {

// Rounding: N = round(pi R / r) balls per ring makes the ring chord 2 R sin(pi/N) the
// bond length a; the row spacing is then chosen so the diagonal bonds have length a too,
// so every triangle is exactly equilateral in 3D. The number of rows is the integer
// nearest to H / spacing + 1, so the actual height differs from H by at most half a
// row spacing; it is reported, not hidden.
HexCylinder make_hex_cylinder(const CylinderSpec& spec) {
  validate(spec);
  HexCylinder out;
  const double R = spec.radius;
  const int N = static_cast<int>(std::lround(M_PI * R / requested_ball_radius(spec)));
  const double bond = 2.0 * R * std::sin(M_PI / N);
  const double half_chord = 2.0 * R * std::sin(M_PI / (2.0 * N));  // horizontal span of a diagonal
  const double spacing = std::sqrt(bond * bond - half_chord * half_chord);
  const int rows = std::max(2, static_cast<int>(std::lround(spec.height / spacing)) + 1);
  const int ext_rows = spec.extension > 0.0 ? std::max(1, static_cast<int>(std::lround(spec.extension / spacing))) : 0;
  const int total_rows = rows + 2 * ext_rows;

  out.balls_per_ring = N;
  out.rows = rows;
  out.extension_rows = ext_rows;
  out.radius = R;
  out.ball_radius = 0.5 * bond;
  out.ratio = R / out.ball_radius;
  out.height = (rows - 1) * spacing;
  out.extension = ext_rows * spacing;
  out.row_spacing = spacing;

  SurfaceMesh& mesh = out.mesh;
  mesh.nodes.reserve(static_cast<std::size_t>(N) * total_rows);
  for (int k = 0; k < total_rows; ++k) {
    const double z = (k - ext_rows) * spacing;
    const double shift = (k % 2) ? M_PI / N : 0.0;  // odd rows sit half a spacing round
    for (int j = 0; j < N; ++j) {
      const double theta = 2.0 * M_PI * j / N + shift;
      mesh.nodes.emplace_back(R * std::cos(theta), R * std::sin(theta), z);
    }
  }
  auto id = [N](int row, int j) { return row * N + ((j % N) + N) % N; };
  mesh.triangles.reserve(2 * static_cast<std::size_t>(N) * (total_rows - 1));
  for (int k = 0; k + 1 < total_rows; ++k) {
    for (int j = 0; j < N; ++j) {
      if (k % 2 == 0) {  // upper node j lies between lower nodes j and j+1
        mesh.triangles.push_back({id(k, j), id(k, j + 1), id(k + 1, j)});
        mesh.triangles.push_back({id(k, j + 1), id(k + 1, j + 1), id(k + 1, j)});
      } else {  // upper node j+1 lies between lower nodes j and j+1
        mesh.triangles.push_back({id(k, j), id(k, j + 1), id(k + 1, j + 1)});
        mesh.triangles.push_back({id(k, j), id(k + 1, j + 1), id(k + 1, j)});
      }
    }
  }
  auto row_nodes = [&](int first_row, int last_row) {
    std::vector<int> set;
    for (int k = first_row; k <= last_row; ++k)
      for (int j = 0; j < N; ++j) set.push_back(id(k, j));
    return set;
  };
  const int bottom = ext_rows, top = ext_rows + rows - 1;
  mesh.node_sets["bottom_ring"] = row_nodes(bottom, bottom);
  mesh.node_sets["top_ring"] = row_nodes(top, top);
  mesh.node_sets["bottom_end"] = row_nodes(0, 0);
  mesh.node_sets["top_end"] = row_nodes(total_rows - 1, total_rows - 1);
  if (ext_rows > 0) {
    mesh.node_sets["bottom_band"] = row_nodes(0, bottom);
    mesh.node_sets["top_band"] = row_nodes(top, total_rows - 1);
  }
  return out;
}

}  // namespace flexmem::meshes
