#include "io/xdmf_writer.hpp"

#include <sstream>

namespace flexmem::io {
namespace {

void grid(std::ostringstream& x, const XdmfMembraneFields& f, const std::string& name, const std::string& geometry) {
  x << "    <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
    << "      <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << f.triangles << "\">\n"
    << "        <DataItem Dimensions=\"" << f.triangles << " 3\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">"
    << f.h5_file << ":" << f.triangles_dataset << "</DataItem>\n      </Topology>\n"
    << "      <Geometry GeometryType=\"XYZ\">\n"
    << "        <DataItem Dimensions=\"" << f.nodes << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
    << f.h5_file << ":" << geometry << "</DataItem>\n      </Geometry>\n";
  for (const auto& [path, comps] : f.node_fields) {
    const std::string label = path.substr(path.find_last_of('/') + 1);
    x << "      <Attribute Name=\"" << label << "\" AttributeType=\"" << (comps == 3 ? "Vector" : "Scalar")
      << "\" Center=\"Node\">\n        <DataItem Dimensions=\"" << f.nodes << (comps == 3 ? " 3" : "")
      << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << f.h5_file << ":" << path
      << "</DataItem>\n      </Attribute>\n";
  }
  x << "    </Grid>\n";
}

}  // namespace

std::string membrane_xdmf(const XdmfMembraneFields& f) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  grid(x, f, "membrane", f.nodes_dataset);
  if (!f.deformed_dataset.empty()) grid(x, f, "membrane_deformed_scaled", f.deformed_dataset);
  x << "  </Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace flexmem::io
