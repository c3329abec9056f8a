#pragma once
// XDMF (v3) sidecar text for a triangulated membrane stored in an HDF5 file, so ParaView
// opens the reference and the (scaled) deformed membrane with the displacement field.
#include <string>
#include <vector>

namespace flexmem::io {

struct XdmfMembraneFields {
  std::string h5_file;       // file name relative to the .xdmf
  long long nodes = 0, triangles = 0;
  std::string nodes_dataset = "/mesh/nodes";          // n x 3
  std::string triangles_dataset = "/mesh/triangles";  // m x 3, int64
  std::string deformed_dataset;                       // n x 3, optional second grid
  std::vector<std::pair<std::string, int>> node_fields;  // dataset path -> components (1 or 3)
};

std::string membrane_xdmf(const XdmfMembraneFields& fields);

}  // namespace flexmem::io
